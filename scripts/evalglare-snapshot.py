#!/usr/bin/env python3
"""A snapshot of an evalglare binary on every evalglare golden command line (the .cmd files of
fixtures/golden/evalglare-rs, -centres, -vth and the manifests of -messages, -multi): per case
the exit status, hashes of stdout and stderr and of each picture it writes (CAPDATE/GMT lines
dropped). For behaviour-preserving changes: run it with the old and the new binary, each
copied to the same path (the pictures' headers record argv[0]), and compare the two files.

usage: scripts/evalglare-snapshot.py BIN REPO OUTFILE   (runs in a scratch copy of fixtures/
under /tmp/egs/w, with ../shared linked to REPO/../shared for the measured photograph)
"""
import os, sys, subprocess, shutil, glob, hashlib
bin_, repo, outfile = sys.argv[1:4]
work = '/tmp/egs/w'; shutil.rmtree(work, ignore_errors=True); os.makedirs(work)
root = os.path.join(work, 'root'); os.makedirs(root)
shutil.copytree(os.path.join(repo, 'fixtures'), os.path.join(root, 'fixtures'))
os.symlink(os.path.abspath(os.path.join(repo, '..', 'shared')), os.path.join(work, 'shared'))
cases = []
for d in ['evalglare-rs', 'evalglare-centres', 'evalglare-vth']:
    for c in sorted(glob.glob(os.path.join(root, 'fixtures/golden', d, '*.cmd'))):
        words = open(c).read().split()[1:]
        name = d + '/' + os.path.basename(c)[:-4]
        words = [os.path.join(work, 'out-' + name.replace('/', '_') + '.hdr') if w == 'CHECK' else w for w in words]
        cases.append((name, words, None))
for d in ['evalglare-messages', 'evalglare-multi']:
    for line in open(os.path.join(root, 'fixtures/golden', d, 'manifest.tsv')):
        f = line.rstrip('\n').split('\t')
        cases.append((d + '/' + f[0], f[5:], None if f[2] == '-' else f[2]))
def clean(b):
    return b'\n'.join(l for l in b.split(b'\n') if not (l.startswith(b'CAPDATE=') or l.startswith(b'GMT=')))
with open(outfile, 'w') as out:
    for name, args, stdin in cases:
        before = {p: os.path.getmtime(p) for p in glob.glob(work + '/**/*', recursive=True) if os.path.isfile(p)}
        inp = open(os.path.join(root, stdin), 'rb') if stdin else subprocess.DEVNULL
        r = subprocess.run([bin_] + args, cwd=root, stdin=inp, capture_output=True)
        h = hashlib.sha1(r.stdout).hexdigest()[:16] + ' ' + hashlib.sha1(r.stderr).hexdigest()[:16]
        files = []
        for p in sorted(glob.glob(work + '/**/*', recursive=True)):
            if os.path.isfile(p) and (p not in before or os.path.getmtime(p) != before[p]):
                files.append(os.path.relpath(p, work) + ':' + hashlib.sha1(clean(open(p, 'rb').read())).hexdigest()[:16])
        out.write(f"{name} rc={r.returncode} {h} {' '.join(files)}\n")
print(len(cases), 'cases')
shutil.rmtree(work)
