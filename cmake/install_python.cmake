# Run by `cmake --install` (CMakeLists.txt sets RD_PY_SRC, RD_PY_VER,
# RD_PY_DIR, RD_PY_LIB before it): the Python package python/rotordyn into the
# dist-packages folder Debian's python3 searches under the install prefix,
#   prefix /usr          -> lib/python3/dist-packages (Debian's own packages)
#   any other prefix     -> lib/python3.X/dist-packages (site.py searches
#                           /usr/local/lib/python3.X/dist-packages)
# or RD_PY_DIR (relative to the prefix) when set, with rotordyn/_config.py
# naming the installed librotordyn.so (rotordyn/_lib.py looks there).
set(prefix "$ENV{DESTDIR}${CMAKE_INSTALL_PREFIX}")
if(RD_PY_DIR)
  set(dir "${RD_PY_DIR}")
elseif(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(dir "lib/python3/dist-packages")
else()
  set(dir "lib/python${RD_PY_VER}/dist-packages")
endif()
file(INSTALL "${RD_PY_SRC}" DESTINATION "${prefix}/${dir}" PATTERN "__pycache__" EXCLUDE)
file(WRITE "${prefix}/${dir}/rotordyn/_config.py"
     "# Written by cmake --install: the librotordyn.so installed with this package.\n"
     "LIBRARY = \"${CMAKE_INSTALL_PREFIX}/${RD_PY_LIB}\"\n")
message(STATUS "Installing: ${prefix}/${dir}/rotordyn (Python package)")
