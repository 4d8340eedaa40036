cmake_minimum_required(VERSION 3.25)
project(panomap VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(PANOMAP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PANOMAP_FUZZ "Build libFuzzer targets (clang only)" OFF)
option(PANOMAP_BENCH "Build the benchmarks" ON)
option(PANOMAP_TESTS "Build the tests" ON)
if(PANOMAP_FUZZ)
  # The fuzzers run with ASan+UBSan, and so must everything that links the instrumented library.
  set(PANOMAP_SANITIZE ON)
endif()

find_package(GDAL CONFIG REQUIRED)
find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
# OpenImageIO through pkg-config: Debian's CMake config also declares its command-line tools
# (iconvert, oiiotool, ...) and fails when openimageio-tools is not installed.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
# Names on the map: Pango shapes the text (HarfBuzz, fontconfig), Cairo draws it.
pkg_check_modules(PANGOCAIRO REQUIRED IMPORTED_TARGET pangocairo cairo)
# panomap serve's HTTP (issue 41): Debian's cpp-httplib is a compiled library (with TLS, zlib
# and brotli, which its pkg-config flags switch on in the header too).
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
# 8-bit PNGs (issue 44): libdeflate deflates, libpng frames the chunks.
pkg_check_modules(PNGENC REQUIRED IMPORTED_TARGET libdeflate libpng)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
if(PANOMAP_TESTS)
  find_package(GTest REQUIRED)
endif()
if(PANOMAP_BENCH)
  find_package(benchmark REQUIRED)
endif()

# One place for warnings, so every target gets the same set.
add_library(panomap_warnings INTERFACE)
target_compile_options(panomap_warnings INTERFACE -Wall -Wextra -Wpedantic
                       -Wno-missing-field-initializers $<$<CXX_COMPILER_ID:GNU>:-Wshadow=local>)

add_library(panomap_sanitize INTERFACE)
if(PANOMAP_SANITIZE)
  target_compile_options(panomap_sanitize INTERFACE -fsanitize=address,undefined
                         -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(panomap_sanitize INTERFACE -fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
# The commit goes into `panomap --version`, regenerated at every build.
add_custom_target(panomap_git_commit
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${PROJECT_BINARY_DIR}/gen/git_commit.h
          -P ${PROJECT_SOURCE_DIR}/cmake/git_commit.cmake
  BYPRODUCTS ${PROJECT_BINARY_DIR}/gen/git_commit.h)

# One library per stage folder of src/, each linking only the folders below it (issue 43). A
# layer's include path is a folder of links to itself and those below, so an include of a
# folder above it does not build. Data flows one way: terrain -> view -> render ... -> app.
function(panomap_layer name)
  file(GLOB srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${name}/*.cpp)
  list(FILTER srcs EXCLUDE REGEX "_test\\.cpp$|/main\\.cpp$")
  set(inc ${PROJECT_BINARY_DIR}/layers/${name})
  file(MAKE_DIRECTORY ${inc})
  foreach(d ${name} ${ARGN})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/src/${d} ${inc}/${d} SYMBOLIC)
  endforeach()
  add_library(panomap_${name} STATIC ${srcs})
  target_include_directories(panomap_${name} PUBLIC ${inc})
  foreach(d ${ARGN})
    target_link_libraries(panomap_${name} PUBLIC panomap_${d})
  endforeach()
  target_link_libraries(panomap_${name} PRIVATE panomap_warnings panomap_sanitize
                        INTERFACE panomap_sanitize)
  if(PANOMAP_FUZZ)  # instrument the library too, so the fuzzers see coverage inside it
    target_compile_options(panomap_${name} PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
  endif()
endfunction()

panomap_layer(core)
target_link_libraries(panomap_core PUBLIC TBB::tbb spdlog::spdlog fmt::fmt ${CMAKE_DL_LIBS})
target_compile_definitions(panomap_core PRIVATE PANOMAP_INSTALL_BINDIR="${CMAKE_INSTALL_BINDIR}"
                           PANOMAP_INSTALL_LIBDIR="${CMAKE_INSTALL_LIBDIR}")
# Every OpenImageIO call is in this module, opened when a TIFF, EXR, JPEG or sky image needs
# it (core/oiio.h): linked into the program, its 260 libraries cost every run 0.24 s to bind.
add_library(panomap-oiio MODULE src/oiio/module.cpp)
set_target_properties(panomap-oiio PROPERTIES PREFIX "")
target_include_directories(panomap-oiio PRIVATE src)
target_link_libraries(panomap-oiio PRIVATE PkgConfig::OIIO panomap_warnings panomap_sanitize)
add_dependencies(panomap_core panomap-oiio)
panomap_layer(terrain core)
target_link_libraries(panomap_terrain PUBLIC GDAL::GDAL tomlplusplus::tomlplusplus)
panomap_layer(render core terrain)
target_link_libraries(panomap_render PUBLIC embree)
panomap_layer(view core terrain render)
panomap_layer(compose core render)
panomap_layer(shade core terrain render view compose)
panomap_layer(labels core terrain render view)
target_link_libraries(panomap_labels PUBLIC PkgConfig::PANGOCAIRO)
panomap_layer(strokes core terrain render view shade)
panomap_layer(io core terrain render view shade compose labels strokes)
target_link_libraries(panomap_io PUBLIC PkgConfig::PANGOCAIRO PkgConfig::PNGENC
                      nlohmann_json::nlohmann_json)
panomap_layer(app core terrain render view shade compose labels strokes io)
add_dependencies(panomap_app panomap_git_commit)
target_include_directories(panomap_app PRIVATE ${PROJECT_BINARY_DIR}/gen)
target_link_libraries(panomap_app PUBLIC CLI11::CLI11 PkgConfig::HTTPLIB)
# Styles and brushes: share/panomap under the install prefix, found relative to the binary;
# from a build folder, the source tree.
target_compile_definitions(panomap_app PUBLIC PANOMAP_VERSION="${PROJECT_VERSION}"
                           PANOMAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           PANOMAP_INSTALL_DATADIR="${CMAKE_INSTALL_DATADIR}/panomap")

# Everything, for the tests, benchmarks and tools, which may look at any layer.
add_library(panomap_lib INTERFACE)
target_link_libraries(panomap_lib INTERFACE panomap_app)
target_include_directories(panomap_lib INTERFACE src)

# The program is panomap-core; `panomap` (src/launcher) starts it with malloc's huge pages.
add_executable(panomap-core src/app/main.cpp)
target_link_libraries(panomap-core PRIVATE panomap_lib panomap_warnings)
add_executable(panomap src/launcher/main.cpp)
target_link_libraries(panomap PRIVATE panomap_warnings)
target_link_options(panomap PRIVATE -Wl,--as-needed)
add_dependencies(panomap panomap-core)

if(PANOMAP_TESTS)
  enable_testing()
  file(GLOB PANOMAP_TEST_SOURCES CONFIGURE_DEPENDS
       src/*/*_test.cpp tests/*_test.cpp tests/*/*_test.cpp)
  add_executable(panomap_tests ${PANOMAP_TEST_SOURCES})
  # The tests read images back through OpenImageIO themselves.
  target_link_libraries(panomap_tests PRIVATE panomap_lib panomap_warnings GTest::gtest_main
                        PkgConfig::OIIO)
  target_include_directories(panomap_tests PRIVATE tests)
  target_compile_definitions(panomap_tests PRIVATE PANOMAP_BINARY="$<TARGET_FILE:panomap>"
                             PANOMAP_FIGURES_BINARY="$<TARGET_FILE:panomap_figures>")
  add_dependencies(panomap_tests panomap panomap_figures)
  include(GoogleTest)
  gtest_discover_tests(panomap_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  # panomap serve's page in a real browser (issue 41): Debian's Chromium and ChromeDriver,
  # driven by Debian's python3-selenium (so /usr/bin/python3, never a pyenv one).
  add_test(NAME Browser.ServePage
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/browser/serve_page.py
                   $<TARGET_FILE:panomap> ${PROJECT_SOURCE_DIR}/data/test/zion_srtm.tif)
  set_tests_properties(Browser.ServePage PROPERTIES TIMEOUT 300)
  # The QGIS plugin under Debian's headless qgis_process (issue 42), with this build's panomap.
  add_test(NAME QGIS.Plugin
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/qgis/plugin_test.py
                   ${PROJECT_SOURCE_DIR} $<TARGET_FILE_DIR:panomap>)
  set_tests_properties(QGIS.Plugin PROPERTIES TIMEOUT 900)
endif()

if(PANOMAP_BENCH)
  file(GLOB PANOMAP_BENCHES CONFIGURE_DEPENDS bench/*.cpp)
  foreach(b ${PANOMAP_BENCHES})
    get_filename_component(name ${b} NAME_WE)
    add_executable(bench_${name} ${b})
    target_link_libraries(bench_${name} PRIVATE panomap_lib benchmark::benchmark)
    target_include_directories(bench_${name} PRIVATE bench)
  endforeach()
endif()

if(PANOMAP_FUZZ)
  foreach(f fuzz_config fuzz_dem)
    add_executable(${f} tests/fuzz/${f}.cpp)
    target_compile_options(${f} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(${f} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(${f} PRIVATE panomap_lib)
  endforeach()
endif()

# One-off generator of the committed brush images (brushes/); not needed to build panomap.
add_executable(make_brushes EXCLUDE_FROM_ALL tools/make_brushes.cpp)
target_link_libraries(make_brushes PRIVATE PkgConfig::OIIO)

# Issue 18's seam figure: a tiled render against the untiled one.
add_executable(panomap_seams EXCLUDE_FROM_ALL tools/seams.cpp)
target_link_libraries(panomap_seams PRIVATE panomap_lib panomap_warnings)

# The issues' figures (frame fill, horizon dE, far/near contrast, texture) from a --layers folder;
# tools/figures.sh runs it over the bundled DEMs.
add_executable(panomap_figures tools/figures.cpp)
target_link_libraries(panomap_figures PRIVATE PkgConfig::OIIO panomap_warnings)
target_include_directories(panomap_figures PRIVATE src)

# Install layout (the Debian package): bin/panomap, lib/<arch>/panomap/panomap-oiio.so,
# share/panomap/{styles,brushes,data}, share/doc/panomap.
install(TARGETS panomap panomap-core RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS panomap-oiio LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/panomap)
install(DIRECTORY styles brushes web DESTINATION ${CMAKE_INSTALL_DATADIR}/panomap)
# The QGIS plugin (issue 42), in QGIS's system plugin folder.
install(DIRECTORY qgis/panomap DESTINATION ${CMAKE_INSTALL_DATADIR}/qgis/python/plugins
        PATTERN "__pycache__" EXCLUDE)
install(FILES data/mt_rainier_srtm3.tif DESTINATION ${CMAKE_INSTALL_DATADIR}/panomap/data)
install(FILES README.md docs/scene.md docs/styles.md docs/stats.schema.json
        DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES data/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR} RENAME DATA.md)

# `scripts/package`: a .deb whose dependencies come from the shared libraries the binary links.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME panomap)
set(CPACK_PACKAGE_CONTACT "panomap developers <panomap@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Panorama maps painted from a DEM and a land cover")
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
    "Paints panorama maps in the manner of Heinrich Berann and James Niehues from GIS data\n(Bratkova, Shirley and Thompson, Expressive rendering of mountainous terrain).")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# The label fonts (the libraries come from shlibdeps): Latin, Greek, Cyrillic and CJK.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "fonts-noto-core, fonts-noto-cjk")
# animate --video runs ffmpeg. Dask (scripts/render-dask) only spreads a plan's tiles across
# machines, and its Recommends chain (pandas, numba, pip) pulls in a compiler: a Suggests
# (issue 42), as QGIS is, which finds the plugin's files where it is installed.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "ffmpeg")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "python3-distributed, qgis")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_PACKAGE_INSTALL_DIRECTORY panomap)
set(CPACK_STRIP_FILES ON)
include(CPack)
