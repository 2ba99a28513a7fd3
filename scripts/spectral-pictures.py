#!/usr/bin/env python3
"""Hyperspectral test pictures (6.0a's FORMAT=Radiance_spectra: NCOMP= mantissas and one
exponent a pixel, flat) for pfilt's spectral goldens, written into the directory given:
smooth spectra over a gradient with a small bright source (for -n and the two-pass
exposure), several sample counts (4 to 24, and 30, which 6.0a cuts to 24), wavelength
ranges inside, outside and reversed against the RGB peaks, and pictures 6.0a refuses
(NCOMP 2, NCOMP 3 with the spectral format, NCOMP 5 with RGBE, a 20 nm range) or
truncates. Run by scripts/golden-pfilt-spectral.sh."""
import sys, math, os
os.chdir(sys.argv[1])
def pic(name, nc, w, h, fmt="Radiance_spectra", splits="780 588 480 380", hot=True, extra="", body_trunc=None, ncomp_line=True):
    hdr = "#?RADIANCE\n" + extra
    if ncomp_line: hdr += "NCOMP=%d\n" % nc
    if splits is not None: hdr += "WAVELENGTH_SPLITS= %s\n" % splits
    hdr += "FORMAT=%s\n\n-Y %d +X %d\n" % (fmt, h, w)
    out = bytearray(hdr.encode())
    for y in range(h):
        for x in range(w):
            vals = []
            for i in range(nc):
                v = 0.02 + 0.5*(x+1)/w*(1+math.sin(i*0.7+y*0.3))*(0.3+0.7*(i%3)/2) + 0.001*y
                if hot and abs(x-w*0.6)<1.5 and abs(y-h*0.4)<1.5:
                    v *= 3000*(1+0.1*i)
                vals.append(v)
            p = max(vals)
            m, e = math.frexp(p)
            d = m*256.0/p
            out += bytes(int(v*d) for v in vals) + bytes([e+128])
    if body_trunc: out = out[:body_trunc]
    open(name, "wb").write(out)
pic("s4.hdr", 4, 23, 17)
pic("s6.hdr", 6, 31, 20)
pic("s8.hdr", 8, 40, 30)
pic("s12.hdr", 12, 17, 13)
pic("s18.hdr", 18, 21, 15)
pic("s24.hdr", 24, 19, 14)
pic("s5-nosplits.hdr", 5, 20, 12, splits=None)
pic("s7-ir.hdr", 7, 25, 16, splits="1000 800 700 600")
pic("s9-reversed.hdr", 9, 22, 14, splits="380 480 588 780")
pic("s10-wide.hdr", 10, 26, 18, splits="830 600 500 360")
pic("s4-narrow.hdr", 4, 10, 8, splits="600 590 580 560")
pic("s3-spectra.hdr", 3, 10, 8)
pic("s5-rgbe.hdr", 5, 10, 8, fmt="32-bit_rle_rgbe")
pic("s30.hdr", 30, 12, 9)
pic("s6-trunc.hdr", 6, 30, 20, body_trunc=2500)
pic("s2.hdr", 2, 10, 8)
pic("s8-view.hdr", 8, 40, 10, extra="VIEW= -vtc -vh 360 -vv 60\nEXPOSURE=2\nPIXASPECT=1.5\n")
