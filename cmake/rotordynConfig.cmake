# CMake package config for an installed rotordyn: find_package(rotordyn) -> rotordyn::rotordyn_lib
include(CMakeFindDependencyMacro)
find_dependency(PkgConfig)
find_dependency(Ceres 2.1)
find_dependency(SUNDIALS 6.4 COMPONENTS ida nvecserial sunmatrixdense sunlinsoldense sunmatrixband
                sunlinsolband sunmatrixsparse sunlinsolklu)
find_dependency(Threads)
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
include(${CMAKE_CURRENT_LIST_DIR}/rotordynTargets.cmake)
