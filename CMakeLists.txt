cmake_minimum_required(VERSION 3.25)
project(panomap VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(PANOMAP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PANOMAP_FUZZ "Build libFuzzer targets (clang only)" OFF)
option(PANOMAP_BENCH "Build the benchmarks" ON)

find_package(GDAL CONFIG REQUIRED)
find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(OpenImageIO REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(GTest REQUIRED)
if(PANOMAP_BENCH)
  find_package(benchmark REQUIRED)
endif()

# One place for warnings, so every target gets the same set.
add_library(panomap_warnings INTERFACE)
target_compile_options(panomap_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow=local
                       -Wno-missing-field-initializers)

add_library(panomap_sanitize INTERFACE)
if(PANOMAP_SANITIZE)
  target_compile_options(panomap_sanitize INTERFACE -fsanitize=address,undefined
                         -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(panomap_sanitize INTERFACE -fsanitize=address,undefined)
endif()

file(GLOB PANOMAP_SOURCES CONFIGURE_DEPENDS
     src/core/*.cpp src/terrain/*.cpp src/render/*.cpp src/shade/*.cpp
     src/strokes/*.cpp src/compose/*.cpp src/app/*.cpp)
list(FILTER PANOMAP_SOURCES EXCLUDE REGEX "_test\\.cpp$|/main\\.cpp$")

add_library(panomap_lib STATIC ${PANOMAP_SOURCES})
target_include_directories(panomap_lib PUBLIC src)
target_compile_definitions(panomap_lib PUBLIC PANOMAP_VERSION="${PROJECT_VERSION}"
                           PANOMAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(panomap_lib PUBLIC GDAL::GDAL embree TBB::tbb OpenImageIO::OpenImageIO
                      tomlplusplus::tomlplusplus CLI11::CLI11 spdlog::spdlog
                      PRIVATE panomap_warnings panomap_sanitize)
target_link_libraries(panomap_lib INTERFACE panomap_sanitize)

add_executable(panomap src/app/main.cpp)
target_link_libraries(panomap PRIVATE panomap_lib panomap_warnings)

enable_testing()
file(GLOB PANOMAP_TESTS CONFIGURE_DEPENDS src/*/*_test.cpp tests/*_test.cpp tests/*/*_test.cpp)
add_executable(panomap_tests ${PANOMAP_TESTS})
target_link_libraries(panomap_tests PRIVATE panomap_lib panomap_warnings GTest::gtest_main)
target_include_directories(panomap_tests PRIVATE tests)
target_compile_definitions(panomap_tests PRIVATE
  PANOMAP_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
  PANOMAP_BINARY="$<TARGET_FILE:panomap>")
add_dependencies(panomap_tests panomap)
include(GoogleTest)
gtest_discover_tests(panomap_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

if(PANOMAP_BENCH)
  file(GLOB PANOMAP_BENCHES CONFIGURE_DEPENDS bench/*.cpp)
  foreach(b ${PANOMAP_BENCHES})
    get_filename_component(name ${b} NAME_WE)
    add_executable(bench_${name} ${b})
    target_link_libraries(bench_${name} PRIVATE panomap_lib benchmark::benchmark)
    target_include_directories(bench_${name} PRIVATE bench)
    target_compile_definitions(bench_${name} PRIVATE
      PANOMAP_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
  endforeach()
endif()

if(PANOMAP_FUZZ)
  # Instrument the library too, so the fuzzers see coverage inside it.
  target_compile_options(panomap_lib PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
  foreach(f fuzz_config fuzz_dem)
    add_executable(${f} tests/fuzz/${f}.cpp)
    target_compile_options(${f} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(${f} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(${f} PRIVATE panomap_lib)
  endforeach()
endif()

# One-off generator of the committed brush images (brushes/); not needed to build panomap.
add_executable(make_brushes EXCLUDE_FROM_ALL tools/make_brushes.cpp)
target_link_libraries(make_brushes PRIVATE OpenImageIO::OpenImageIO)
