#!/usr/bin/env python3
"""Coloured Klems files for the BSDF goldens (scripts/golden-bsdf.sh), from files that
the reference's bsdf2klems writes (photopic only):

  bsdf-colour-channels.py splice Y.xml X.xml Z.xml   the WavelengthData blocks of X.xml and
        Z.xml (bsdf2klems of the CIE-X and CIE-Z functions) added to Y.xml as CIE-X, CIE-Z
  bsdf-colour-channels.py splice-uv Y.xml U.xml V.xml   the same for a tensor-tree file:
        the blocks of U.xml and V.xml (bsdf2ttree of the u' and v' functions) added as the
        CIE-u and CIE-v trees
  bsdf-colour-channels.py lattice Y.xml              CIE-X and CIE-Z blocks written from
        Y.xml's values, reflection at u',v' = 80/410, 180/410 and transmission at 95/410,
        198/410: chromaticities on the lattice that 6.0a stores them on (ccolor.c
        c_encodeChroma), so that its random rounding has nothing to round
"""
import re
import sys

BLOCK = r'\t<WavelengthData>.*?</WavelengthData>\n'


def blocks(text):
    return re.findall(BLOCK, text, re.S)


def renamed(block, name):
    return block.replace('>Visible</Wavelength>', '>%s</Wavelength>' % name)


def insert(text, extra, name):
    i = text.rindex('</Layer>')
    return (text[:i] + extra + text[i:]).replace('<Name></Name>', '<Name>%s</Name>' % name)


def lattice_ratios(u, v):
    up, vp = u / 410, v / 410
    d = 1 / (6 * up - 16 * vp + 12)
    x, y = 9 * up * d, 4 * vp * d
    return x / y, (1 - x - y) / y


def scaled(block, name, f):
    head, rest = renamed(block, name).split('<ScatteringData>')
    data, tail = rest.split('</ScatteringData>')
    vals = ['%.9g' % (float(v) * f) for v in data.replace(',', ' ').split()]
    return head + '<ScatteringData>\n' + '\n'.join(vals) + '\n</ScatteringData>' + tail


def main():
    mode, files = sys.argv[1], sys.argv[2:]
    y = open(files[0]).read()
    if mode in ('splice', 'splice-uv'):
        names = ['CIE-X', 'CIE-Z'] if mode == 'splice' else ['CIE-u', 'CIE-v']
        extra = ''
        for f, name in zip(files[1:3], names):
            extra += ''.join(renamed(b, name) for b in blocks(open(f).read()))
        out = insert(y, extra, 'coloured test glazing')
    elif mode == 'lattice':
        kr, kt = lattice_ratios(80, 180), lattice_ratios(95, 198)
        extra = ''
        for ch, name in enumerate(['CIE-X', 'CIE-Z']):
            for b in blocks(y):
                extra += scaled(b, name, (kr if 'Reflection' in b else kt)[ch])
        out = insert(y, extra, 'lattice-coloured lobes')
    else:
        sys.exit('usage: bsdf-colour-channels.py splice Y X Z | splice-uv Y U V | lattice Y')
    sys.stdout.write(out)


main()
