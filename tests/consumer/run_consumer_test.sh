#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The installed package as a user sees it. Installs the build tree BUILD into
# a temporary prefix, then builds tests/consumer/main.cpp against that prefix
# twice, with CMake (find_package(wardtone)) and with pkg-config, runs both
# and checks what they print; with a shared library, also that both programs
# and the installed `wardtone` program load libwardtone.so.MAJOR from the
# prefix.
#
#   run_consumer_test.sh BUILD SOURCE
#
# CTest passes these in the environment (tests/CMakeLists.txt); without them
# the script reads BUILD/CMakeCache.txt or falls back to what is on PATH:
#   WARDTONE_CMAKE       cmake
#   WARDTONE_CONFIG      the configuration to install (multi-config generators)
#   WARDTONE_CXX         the C++ compiler the library was built with
#   WARDTONE_CXX_FLAGS   its CMAKE_CXX_FLAGS (sanitizer builds need them to link)
#   WARDTONE_LIBDIR      CMAKE_INSTALL_LIBDIR
#   WARDTONE_SHARED      1 for a shared library, 0 for a static one
#   WARDTONE_VERSION     the project's version
# The temporary folder is BUILD/install-consumer.XXXXXX; it is removed when
# every check passes and kept, for a look, when one fails.
set -euo pipefail

if [[ $# -ne 2 ]]; then
  echo "usage: $0 BUILD SOURCE" >&2
  exit 2
fi
build=$(cd "$1" && pwd)
source=$(cd "$2" && pwd)

cache_value() {  # the value of a CMakeCache.txt entry, empty when absent
  sed -n "s/^$1:[A-Z]*=//p" "$build/CMakeCache.txt" | head -n 1
}
cmake=${WARDTONE_CMAKE:-$(cache_value CMAKE_COMMAND)}
cmake=${cmake:-cmake}
config=${WARDTONE_CONFIG:-$(cache_value CMAKE_BUILD_TYPE)}
cxx=${WARDTONE_CXX:-$(cache_value CMAKE_CXX_COMPILER)}
cxx=${cxx:-c++}
cxx_flags=${WARDTONE_CXX_FLAGS-$(cache_value CMAKE_CXX_FLAGS)}
libdir=${WARDTONE_LIBDIR:-$(cache_value CMAKE_INSTALL_LIBDIR)}
libdir=${libdir:-lib}
version=${WARDTONE_VERSION:-$(cache_value CMAKE_PROJECT_VERSION)}
if [[ -z ${WARDTONE_SHARED:-} ]]; then
  case $(cache_value BUILD_SHARED_LIBS) in
    OFF | FALSE | NO | 0 | off | false | no) WARDTONE_SHARED=0 ;;
    *) WARDTONE_SHARED=1 ;;
  esac
fi
shared=$WARDTONE_SHARED
major=${version%%.*}

work=$(mktemp -d "$build/install-consumer.XXXXXX")
prefix=$work/prefix
failed=1
finish() {
  if [[ $failed -eq 0 ]]; then
    rm -rf "$work"
  else
    echo "FAILED; the install and the consumer builds are kept in $work" >&2
  fi
}
trap finish EXIT

fail() {
  echo "FAIL: $*" >&2
  exit 1
}
step() { echo "== $*"; }

# The value main.cpp must print, from Ward's formula itself.
expected=$(awk 'BEGIN { printf "%.9f", ((1.219 + 50 ^ 0.4) / (1.219 + 100 ^ 0.4)) ^ 2.5 }')

check_output() {  # NAME OUTPUT: the consumer's printed lines
  local name=$1 output=$2 value
  printf '%s\n' "$output" | sed "s/^/   $name: /"
  grep -qx "version $version" <<<"$output" || fail "$name printed another version than $version"
  value=$(sed -n 's/^ward_multiplier(100, 50) = //p' <<<"$output")
  [[ -n $value ]] || fail "$name printed no ward_multiplier(100, 50)"
  awk -v got="$value" -v want="$expected" 'BEGIN { d = got - want; exit !(d < 1e-7 && d > -1e-7) }' ||
    fail "$name printed ward_multiplier(100, 50) = $value, expected $expected"
}

# A shared library: the program needs libwardtone.so.MAJOR and loads it
# from the prefix, not from the build tree. Static: it needs no libwardtone.
check_linkage() {  # NAME PROGRAM [LD_LIBRARY_PATH]
  local name=$1 program=$2 library_path=${3:-} needed resolved
  needed=$(readelf -d "$program" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p')
  if [[ $shared -eq 1 ]]; then
    grep -qx "libwardtone.so.$major" <<<"$needed" ||
      fail "$name does not need libwardtone.so.$major; it needs: $(tr '\n' ' ' <<<"$needed")"
    resolved=$(env -u LD_LIBRARY_PATH ${library_path:+LD_LIBRARY_PATH="$library_path"} ldd "$program" |
      sed -n "s/^[[:space:]]*libwardtone\.so\.$major => \([^ ]*\) .*/\1/p")
    [[ -n $resolved ]] || fail "ldd finds no libwardtone.so.$major for $name"
    [[ $(realpath "$resolved") == "$(realpath "$prefix/$libdir")"/* ]] ||
      fail "$name loads $resolved, not the library installed in $prefix/$libdir"
    echo "   $name: needs libwardtone.so.$major, loads $resolved"
  else
    if grep -q '^libwardtone' <<<"$needed"; then
      fail "$name needs a shared libwardtone although the library is static"
    fi
    echo "   $name: linked with the static library"
  fi
}

step "install $build into $prefix"
"$cmake" --install "$build" --prefix "$prefix" ${config:+--config "$config"} >"$work/install.log" ||
  { cat "$work/install.log" >&2; fail "cmake --install"; }

for file in include/wardtone/version.hpp include/wardtone/config.hpp include/wardtone/core/ward.hpp \
  "$libdir/cmake/wardtone/wardtoneConfig.cmake" "$libdir/cmake/wardtone/wardtoneConfigVersion.cmake" \
  "$libdir/cmake/wardtone/wardtoneTargets.cmake" "$libdir/pkgconfig/wardtone.pc" bin/wardtone \
  share/man/man1/wardtone.1 share/bash-completion/completions/wardtone share/zsh/site-functions/_wardtone \
  share/fish/vendor_completions.d/wardtone.fish; do
  [[ -f $prefix/$file ]] || fail "the install has no $file"
done
if [[ $shared -eq 1 ]]; then
  real=$prefix/$libdir/libwardtone.so.$version
  [[ -f $real ]] || fail "the install has no $libdir/libwardtone.so.$version"
  [[ -L $prefix/$libdir/libwardtone.so.$major && -L $prefix/$libdir/libwardtone.so ]] ||
    fail "the install lacks the libwardtone.so.$major and libwardtone.so links"
  soname=$(readelf -d "$real" | sed -n 's/.*(SONAME).*\[\(.*\)\]/\1/p')
  [[ $soname == "libwardtone.so.$major" ]] || fail "the SONAME is '$soname', not libwardtone.so.$major"
  echo "   SONAME $soname"
else
  [[ -f $prefix/$libdir/libwardtone.a ]] || fail "the install has no $libdir/libwardtone.a"
fi
# A public header may include only the standard library and other public
# headers (<wardtone/...> or "wardtone/..."); anything else is a private
# header under src/ that the install does not have.
leaks=$(grep -rHnE '^[[:space:]]*#[[:space:]]*include[[:space:]]*["<]' "$prefix/include/wardtone" |
  grep -vE '#[[:space:]]*include[[:space:]]*(<[a-z_0-9/.]+>|["<]wardtone/)' || true)
[[ -z $leaks ]] || fail "installed headers include what the install lacks:
$leaks"

step "the installed wardtone program runs from the prefix"
cli_version=$(env -u LD_LIBRARY_PATH "$prefix/bin/wardtone" --version) || fail "$prefix/bin/wardtone --version"
[[ $cli_version == *"$version"* ]] || fail "wardtone --version printed '$cli_version'"
echo "   $cli_version"
if [[ $shared -eq 1 ]]; then
  # shellcheck disable=SC2016  # a literal $ORIGIN
  readelf -d "$prefix/bin/wardtone" | grep -E '\((RUNPATH|RPATH)\)' | grep -q '\$ORIGIN' ||
    fail "the installed wardtone has no \$ORIGIN-relative RPATH"
  check_linkage "bin/wardtone" "$prefix/bin/wardtone"
fi

# TIFF and OpenEXR are modules of a shared build, opened from the installed
# library's own folder the first time a run writes or reads them (a TIFF
# output is a display image, which wardtone does not read back).
installed_wardtone() { env -u LD_LIBRARY_PATH -u WARDTONE_MODULE_DIR "$prefix/bin/wardtone" "$@"; }
if [[ $(cache_value WARDTONE_WITH_TIFF) == ON ]]; then
  step "the installed wardtone writes TIFF"
  installed_wardtone "$source/sample/daylit_room.hdr" -o "$work/sample.tif" -q || fail "wardtone wrote no TIFF"
  [[ -s $work/sample.tif ]] || fail "sample.tif is empty"
fi
if [[ $(cache_value WARDTONE_WITH_OPENEXR) == ON ]]; then
  step "the installed wardtone writes and reads OpenEXR"
  installed_wardtone "$source/sample/daylit_room.hdr" -o "$work/sample.exr" -q || fail "wardtone wrote no OpenEXR"
  installed_wardtone "$work/sample.exr" -o "$work/sample.png" -q || fail "wardtone read no OpenEXR"
  [[ -s $work/sample.png ]] || fail "sample.png is empty"
fi

step "consumer built with CMake: find_package(wardtone) from CMAKE_PREFIX_PATH=$prefix"
cmake_args=(-S "$source/tests/consumer" -B "$work/cmake-build" -DCMAKE_PREFIX_PATH="$prefix"
  -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_CXX_FLAGS="$cxx_flags" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
[[ -n $config ]] && cmake_args+=(-DCMAKE_BUILD_TYPE="$config")
"$cmake" "${cmake_args[@]}" >"$work/cmake-configure.log" 2>&1 ||
  { cat "$work/cmake-configure.log" >&2; fail "configuring the consumer"; }
found_dir=$(sed -n 's/^wardtone_DIR:PATH=//p' "$work/cmake-build/CMakeCache.txt")
[[ $(realpath "$found_dir") == "$(realpath "$prefix/$libdir/cmake/wardtone")" ]] ||
  fail "find_package(wardtone) found $found_dir, not the temporary install"
"$cmake" --build "$work/cmake-build" ${config:+--config "$config"} >"$work/cmake-build.log" 2>&1 ||
  { cat "$work/cmake-build.log" >&2; fail "building the consumer with CMake"; }
cmake_program=$(find "$work/cmake-build" -type f -name wardtone_consumer -perm -u+x | head -n 1)
[[ -n $cmake_program ]] || fail "the CMake build made no wardtone_consumer"
check_output cmake "$(env -u LD_LIBRARY_PATH "$cmake_program")"
check_linkage cmake "$cmake_program"

step "consumer built with pkg-config: PKG_CONFIG_PATH=$prefix/$libdir/pkgconfig"
export PKG_CONFIG_PATH=$prefix/$libdir/pkgconfig
unset PKG_CONFIG_LIBDIR
pc_version=$(pkg-config --modversion wardtone) || fail "pkg-config finds no wardtone"
[[ $pc_version == "$version" ]] || fail "pkg-config says version $pc_version, not $version"
pc_static=()
[[ $shared -eq 1 ]] || pc_static=(--static)
# shellcheck disable=SC2207  # the flags are words by design
pc_flags=($(pkg-config "${pc_static[@]}" --cflags --libs wardtone)) || fail "pkg-config --cflags --libs wardtone"
echo "   pkg-config ${pc_static[*]} --cflags --libs wardtone: ${pc_flags[*]}"
include_dir=$(pkg-config --variable=includedir wardtone)
[[ $(realpath "$include_dir") == "$(realpath "$prefix/include")" ]] ||
  fail "wardtone.pc's includedir is $include_dir, not $prefix/include"
# shellcheck disable=SC2086  # CMAKE_CXX_FLAGS is a list of words
"$cxx" -std=c++20 $cxx_flags "$source/tests/consumer/main.cpp" -o "$work/pkg-config-consumer" "${pc_flags[@]}" ||
  fail "compiling the consumer with pkg-config's flags"
check_output pkg-config "$(LD_LIBRARY_PATH="$prefix/$libdir" "$work/pkg-config-consumer")"
check_linkage pkg-config "$work/pkg-config-consumer" "$prefix/$libdir"

failed=0
echo "== all checks passed"
