#!/bin/bash
# Build rtrace and rpict of the Radiance source tree (../radiance-src, read-only) with
# -DDISPERSE into directory $1: the oracle for rtrace-rs's -dH+ (dielectric dispersion).
# The reference 6.0a binaries come from Radiance's CMake build, which leaves DISPERSE out
# (only Radiance's SCons build defines it), so they never disperse. Needs gcc; ~2 minutes.
set -euo pipefail
out=${1:?usage: build-radiance-disperse.sh OUTDIR}
src=${RADIANCE_SRC:-$(cd "$(dirname "$0")/../.." && pwd)/radiance-src}/src
mkdir -p "$out/o"
cd "$out"
echo 'char VersionID[]="RADIANCE (radiance-src, -DDISPERSE build)";' > Version.c
# the rtrad library of src/common/CMakeLists.txt, less the TIFF/LogLuv and rad-only parts
COMMON="addobjnotify badarg biggerlib bmalloc bmpfile bsdf bsdf_m bsdf_t byteswap caldefn
calexpr calfunc calprnt ccolor ccyrgb chanvalue clip color colrops cone cvtcmd depthcodec
dircode disk2square ealloc eputs erf error expandarg ezxml face fdate fgetline fgetval
fgetword fixargv0 fltdepth font fputword free_os fropen fvect gethomedir getlibpath getpath
header hilbert idmap image instance interp2d invmat4 jitteraperture lamps linregr loadbsdf
lookup mat4 mesh modobject multisamp myhostname normcodec objset octree otypes paths plocate
portio process quit readfargs readmesh readobj readoct resolu rexpr savestr savqstr sceneio
spec_rgb tcos timegm tmesh triangulate urand urind wordfile words wputs xf zeroes unix_process
strlcpy"
# the radiance library of src/rt/CMakeLists.txt
RT="ambcomp ambient ambio aniso ashikhmin data dielectric fprism freeobjmem func glass
initotypes m_alias m_brdf m_bsdf m_clip m_direct m_mirror m_mist mx_data mx_func noise3 normal
o_cone o_face o_instance o_mesh p_data p_func pmap pmapamb pmapbias pmapcontrib pmapdata
pmapdiag pmapio pmapmat pmapopt pmapparm pmaprand pmapray pmapsrc pmaptype pmutil preload
raytrace renderopts source sphere srcobstr srcsamp srcsupp t_data t_func text virtuals
duphead persist"
CF="-O2 -w -DDISPERSE -Dlinux -D_FILE_OFFSET_BITS=64 -I$src/common -I$src/rt -fcommon"
for f in $COMMON; do [ -f o/c_$f.o ] || gcc $CF -c "$src/common/$f.c" -o o/c_$f.o; done
for f in $RT raycalls raypcalls rayfifo rtmain rtrace rpmain rpict srcdraw; do
  [ -f o/r_$f.o ] || gcc $CF -c "$src/rt/$f.c" -o o/r_$f.o
done
gcc $CF -c Version.c -o o/Version.o
rm -f librtrad.a libradiance.a libraycalls.a
ar rcs librtrad.a o/c_*.o
ar rcs libradiance.a o/Version.o $(for f in $RT; do echo o/r_$f.o; done)
ar rcs libraycalls.a o/r_raycalls.o o/r_raypcalls.o o/r_rayfifo.o
gcc -o rtrace o/r_rtmain.o o/r_rtrace.o -L. -lraycalls -lradiance -lrtrad -lm -lpthread 2>/dev/null
gcc -o rpict o/r_rpmain.o o/r_rpict.o o/r_srcdraw.o -L. -lradiance -lrtrad -lm -lpthread 2>/dev/null
echo "$out/rtrace $out/rpict"
