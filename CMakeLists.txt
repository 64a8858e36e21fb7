cmake_minimum_required(VERSION 3.25)
project(ohref VERSION 0.1.0 LANGUAGES CXX)

# ohref: the CPU reference renderer of the OpenHuman frame. One library per folder
# (ref/, raster/, shading/, post/), the `ohref` executable, GoogleTest suites in CTest.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Release is -O2, not CMake's default -O3: the references are built with the flags the README states.
set(CMAKE_CXX_FLAGS_RELEASE "-O2")
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Determinism: no contraction into FMA, no fast-math (the default, stated here so nobody adds it).
set(OHREF_WARNINGS -Wall -Wextra)
set(OHREF_FP_FLAGS -ffp-contract=off -fno-fast-math)
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  list(APPEND OHREF_FP_FLAGS -fno-finite-math-only)
endif()

find_package(glm REQUIRED)
find_package(embree 3 REQUIRED)
find_package(Imath REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(OpenImageIO REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(TBB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(meshoptimizer REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(ZLIB REQUIRED)
find_package(CLI11 REQUIRED)
find_package(GTest REQUIRED)
# Zstandard, for KTX2 levels with supercompressionScheme 2 (ref/io/ktx2.cpp); Debian's libzstd-dev.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
# Highway (Debian's libhwy-dev), the vector forms of the forward pass and the post passes, with run-time dispatch
# (raster/simd_targets.h, docs/post.md "Vector forms").
pkg_check_modules(HWY REQUIRED IMPORTED_TARGET libhwy)

# Debian 12's OpenImageIO config lists /usr/include/opencv4 as an include directory of its
# target (a build-machine leftover; OIIO's public headers do not need OpenCV). CMake refuses an
# imported target whose include directory does not exist, so drop that entry instead of
# installing OpenCV.
foreach(prop INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
  get_target_property(dirs OpenImageIO::OpenImageIO ${prop})
  if(dirs)
    list(FILTER dirs EXCLUDE REGEX "opencv4")
    set_target_properties(OpenImageIO::OpenImageIO PROPERTIES ${prop} "${dirs}")
  endif()
endforeach()

# Sanitizer and fuzzing builds (docs/robustness.md). OHREF_SANITIZE is a -fsanitize list
# ("address,undefined", "thread") applied to every ohref target, libraries, executables and tests,
# compiled and linked; OHREF_FUZZ (clang only) adds the libFuzzer targets of fuzz/ and builds the
# libraries with the fuzzer's coverage instrumentation. Both keep OHREF_FP_FLAGS.
set(OHREF_SANITIZE "" CACHE STRING "-fsanitize list for every ohref target (e.g. address,undefined or thread); empty: none")
option(OHREF_FUZZ "Build the libFuzzer targets of fuzz/ (needs clang; implies OHREF_SANITIZE=address,undefined when empty)" OFF)
if(OHREF_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "OHREF_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  if(OHREF_SANITIZE STREQUAL "")
    message(STATUS "OHREF_FUZZ: using OHREF_SANITIZE=address,undefined")
    set(OHREF_SANITIZE "address,undefined" CACHE STRING "" FORCE)
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(NOT OHREF_SANITIZE STREQUAL "")
  # Under TSan: full debug info (scripts/tsan.supp names TBB's functions, which line tables alone
  # do not qualify) and TBB's headers left uninstrumented like its library
  # (scripts/tsan-ignore.txt, docs/robustness.md). Line tables are enough for ASan's and UBSan's
  # reports.
  if(OHREF_SANITIZE MATCHES "thread")
    set(OHREF_SANITIZE_FLAGS -g -fsanitize-ignorelist=${CMAKE_CURRENT_SOURCE_DIR}/scripts/tsan-ignore.txt)
  else()
    set(OHREF_SANITIZE_FLAGS -gline-tables-only)
  endif()
  add_compile_options(-fsanitize=${OHREF_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all ${OHREF_SANITIZE_FLAGS})
  add_link_options(-fsanitize=${OHREF_SANITIZE})
endif()

enable_testing()
# Tests share one IBL cache (ref/frame/ibl_cache.h) inside the build tree's Testing folder, so the
# environment's maps are built once per test run, not once per test process.
set(OHREF_TEST_CACHE "${CMAKE_BINARY_DIR}/Testing/ibl-cache")
include(GoogleTest)

# ohref_folder_library(NAME DIRS dir... DEPS target... [TEST_DEPS target...]): every DIR/*.cpp
# except *_test.cpp and main.cpp is the library ohref_NAME, linked to DEPS and nothing else; every
# DIR/*_test.cpp joins the test program NAME_tests, which may also link TEST_DEPS. The rooms and
# what each may use: docs/architecture.md.
function(ohref_folder_library name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "DIRS;DEPS;TEST_DEPS")
  set(srcs "")
  set(tests "")
  foreach(dir ${arg_DIRS})
    file(GLOB dir_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
    file(GLOB dir_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cpp)
    list(APPEND srcs ${dir_srcs})
    list(APPEND tests ${dir_tests})
  endforeach()
  list(FILTER srcs EXCLUDE REGEX "(_test|/main)\\.cpp$")
  if(srcs)
    add_library(ohref_${name} STATIC ${srcs})
    target_include_directories(ohref_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_options(ohref_${name} PRIVATE ${OHREF_WARNINGS} ${OHREF_FP_FLAGS})
    target_link_libraries(ohref_${name} PUBLIC ${arg_DEPS})
  else()
    add_library(ohref_${name} INTERFACE)
    target_include_directories(ohref_${name} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(ohref_${name} INTERFACE ${arg_DEPS})
  endif()
  if(tests)
    add_executable(${name}_tests ${tests})
    target_compile_options(${name}_tests PRIVATE ${OHREF_WARNINGS} ${OHREF_FP_FLAGS})
    target_link_libraries(${name}_tests PRIVATE ohref_${name} ${arg_TEST_DEPS} GTest::gtest_main)
    target_compile_definitions(${name}_tests PRIVATE
      OHREF_SHARED_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../shared"
      OHREF_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
      OHREF_BINARY="$<TARGET_FILE:ohref>")
    gtest_discover_tests(${name}_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "OHREF_CACHE_DIR=${OHREF_TEST_CACHE}")
  endif()
endfunction()

# The rooms, lowest first (docs/architecture.md): raster <- shading <- post; ref/io <- ref/scene
# <- ref/pose <- ref/frame <- ref/verify <- ref/app. Embree only in ref/verify/embree.
ohref_folder_library(raster DIRS raster DEPS glm::glm TBB::tbb Imath::Imath)
ohref_folder_library(shading DIRS shading DEPS ohref_raster PkgConfig::HWY)
ohref_folder_library(post DIRS post DEPS ohref_shading)
# ref/io links no OpenImageIO: what needs it is the plugin libohref_oiio.so below, loaded with
# dlopen on first use (ref/io/image_library.h). Tests may link OpenImageIO to make their inputs.
ohref_folder_library(io DIRS ref/io DEPS ohref_raster OpenEXR::OpenEXR Imath::Imath ZLIB::ZLIB ${CMAKE_DL_LIBS}
  nlohmann_json::nlohmann_json OpenSSL::Crypto PkgConfig::ZSTD TEST_DEPS ohref_scene OpenImageIO::OpenImageIO)
ohref_folder_library(scene DIRS ref/scene ref/scene/builtin DEPS ohref_io ohref_shading
  TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json glm::glm meshoptimizer::meshoptimizer
  TEST_DEPS ohref_pose OpenImageIO::OpenImageIO)
ohref_folder_library(pose DIRS ref/pose DEPS ohref_scene TBB::tbb TEST_DEPS ohref_verify)
ohref_folder_library(frame DIRS ref/frame DEPS ohref_pose ohref_post TEST_DEPS ohref_verify)
ohref_folder_library(verify DIRS ref/verify DEPS ohref_frame)
# The diff report's web page (ref/verify/report_page/: index.html, report.css, report.js), compiled
# into ohref_verify, so that an installed ohref writes reports without the source tree.
include(cmake/embed_text.cmake)
ohref_embed_text(${CMAKE_BINARY_DIR}/report_page_embedded.cpp ref/verify/html_report.h ohref::ref
  ${CMAKE_CURRENT_SOURCE_DIR}/ref/verify/report_page ohref_page
  kReportPageHtml=index.html kReportPageCss=report.css kReportPageJs=report.js)
target_sources(ohref_verify PRIVATE ${CMAKE_BINARY_DIR}/report_page_embedded.cpp)
ohref_folder_library(verify_embree DIRS ref/verify/embree DEPS ohref_verify embree)
ohref_folder_library(app DIRS ref/app DEPS ohref_verify_embree CLI11::CLI11)

# The implementation profiles (docs/profiles.md) built into the binary: profiles/*.json as raw
# string literals, rewritten only when a file changes (an edited profile re-runs CMake).
file(GLOB OHREF_PROFILE_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/profiles/*.json)
set(OHREF_PROFILE_BODY "")
foreach(path IN LISTS OHREF_PROFILE_FILES)
  get_filename_component(profile_name ${path} NAME_WE)
  file(READ ${path} profile_text)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${path})
  if(profile_text MATCHES "\\)ohref_profile\"")
    message(FATAL_ERROR "${path} contains the raw-string delimiter )ohref_profile\"")
  endif()
  string(APPEND OHREF_PROFILE_BODY "    {\"${profile_name}\", R\"ohref_profile(${profile_text})ohref_profile\"},\n")
endforeach()
file(CONFIGURE OUTPUT ${CMAKE_BINARY_DIR}/generated/builtin_profiles.inc CONTENT
"// Generated by CMakeLists.txt from profiles/*.json: do not edit.
constexpr BuiltinProfile kBuiltinProfiles[] = {
${OHREF_PROFILE_BODY}};
" @ONLY)
target_include_directories(ohref_frame PRIVATE ${CMAKE_BINARY_DIR}/generated)

target_compile_definitions(ohref_io PUBLIC OHREF_VERSION="${PROJECT_VERSION}")
# What `ohref bench --json` says of the build.
target_compile_definitions(ohref_app PRIVATE OHREF_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
  OHREF_BUILD_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}" OHREF_BUILD_SANITIZE="${OHREF_SANITIZE}")
# The last place ref/io/image_library.cpp looks for the plugin: this build tree, for programs
# built in other folders of it (ohref-gles); the first is the executable's own folder.
target_compile_definitions(ohref_io PRIVATE OHREF_IMAGE_LIBRARY_BUILD_DIR="${CMAKE_BINARY_DIR}")

# libohref_oiio.so: the image plugin (ref/io/oiio/, ref/io/image_library.h), the one target that
# links OpenImageIO. A module beside the executables of the build tree; everything that runs
# them depends on it, so building ohref builds it. Built with the same sanitizer flags as the
# rest (OHREF_SANITIZE applies to every target).
add_library(ohref_oiio MODULE ref/io/oiio/oiio_image_library.cpp)
target_include_directories(ohref_oiio PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(ohref_oiio PRIVATE ${OHREF_WARNINGS} ${OHREF_FP_FLAGS} -fvisibility=hidden)
target_link_libraries(ohref_oiio PRIVATE OpenImageIO::OpenImageIO)
set_target_properties(ohref_oiio PROPERTIES PREFIX "lib" OUTPUT_NAME ohref_oiio
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
add_dependencies(ohref_io ohref_oiio)

add_executable(ohref ref/app/main.cpp)
target_compile_options(ohref PRIVATE ${OHREF_WARNINGS} ${OHREF_FP_FLAGS})
target_link_libraries(ohref PRIVATE ohref_app)
install(TARGETS ohref RUNTIME DESTINATION bin)
install(TARGETS ohref_oiio LIBRARY DESTINATION lib/ohref)

# Whole-frame, cross-folder and command-line tests.
file(GLOB integration_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*_test.cpp)
if(integration_tests)
  add_executable(integration_tests ${integration_tests})
  target_compile_options(integration_tests PRIVATE ${OHREF_WARNINGS} ${OHREF_FP_FLAGS})
  target_link_libraries(integration_tests PRIVATE ohref_app GTest::gtest_main)
  target_compile_definitions(integration_tests PRIVATE
    OHREF_SHARED_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../shared"
    OHREF_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    OHREF_BINARY="$<TARGET_FILE:ohref>")
  add_dependencies(integration_tests ohref)
  gtest_discover_tests(integration_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "OHREF_CACHE_DIR=${OHREF_TEST_CACHE}")
endif()

# The GLBs `ohref export-scene` writes through the Khronos glTF-Validator (tools/gltf-validate:
# builtin:human and a plain triangle; .ci/run adds the shared assets). Skipped, saying why, when
# node or the validator's node_modules (`npm ci` in tools/gltf-validate) is missing.
add_test(NAME GltfValidator.ExportedGlbsAreValid
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/gltf-validate/check-exports.sh --no-assets $<TARGET_FILE:ohref>)
set_tests_properties(GltfValidator.ExportedGlbsAreValid PROPERTIES SKIP_RETURN_CODE 77)

# The ThreadSanitizer canary (tests/tsan_canary.cpp, docs/robustness.md): a deliberate race
# between two chunks of ohref::parallelFor that TSan must report through the annotations, the
# ignorelist and scripts/tsan.supp; the test passes only on that report (its exit status, 66
# after a report, is ignored). Named *Thread* so `ctest -R Thread` runs it with the others.
if(OHREF_SANITIZE MATCHES "thread")
  add_executable(tsan_canary tests/tsan_canary.cpp)
  target_compile_options(tsan_canary PRIVATE ${OHREF_WARNINGS})
  target_link_libraries(tsan_canary PRIVATE ohref_raster)
  add_test(NAME TsanCanary.ThreadRaceBetweenChunksIsReported COMMAND tsan_canary)
  set_tests_properties(TsanCanary.ThreadRaceBetweenChunksIsReported PROPERTIES
    PASS_REGULAR_EXPRESSION "WARNING: ThreadSanitizer: data race.*ohrefTsanCanaryWrite")
endif()

# libFuzzer targets (fuzz/*.cpp, one target each; docs/robustness.md).
if(OHREF_FUZZ)
  file(GLOB fuzz_targets CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_*.cpp)
  # Each target links the rooms it reaches and no more.
  set(OHREF_FUZZ_LINK_fuzz_gltf ohref_pose)
  set(OHREF_FUZZ_LINK_fuzz_job ohref_scene)
  set(OHREF_FUZZ_LINK_fuzz_pose ohref_pose)
  set(OHREF_FUZZ_LINK_fuzz_image ohref_verify)
  set(OHREF_FUZZ_LINK_fuzz_ktx2 ohref_scene)
  foreach(src ${fuzz_targets})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_compile_options(${name} PRIVATE ${OHREF_WARNINGS} ${OHREF_FP_FLAGS})
    target_link_libraries(${name} PRIVATE ${OHREF_FUZZ_LINK_${name}})
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()

# The GLES 3.0 backend (backends/gles, docs/gles.md): optional, on by default when EGL and GLESv2
# are found, so the reference still builds where no GL exists.
find_path(OHREF_EGL_INCLUDE EGL/egl.h)
find_path(OHREF_GLES3_INCLUDE GLES3/gl3.h)
find_library(OHREF_EGL_LIBRARY EGL)
find_library(OHREF_GLESV2_LIBRARY GLESv2)
if(OHREF_EGL_INCLUDE AND OHREF_GLES3_INCLUDE AND OHREF_EGL_LIBRARY AND OHREF_GLESV2_LIBRARY)
  set(OHREF_GLES_FOUND ON)
else()
  set(OHREF_GLES_FOUND OFF)
endif()
option(OHREF_GLES "Build ohref-gles, the GLES 3.0 backend (needs EGL and GLESv2)" ${OHREF_GLES_FOUND})
if(OHREF_GLES)
  if(NOT OHREF_GLES_FOUND)
    message(FATAL_ERROR "OHREF_GLES is on but EGL or GLESv2 was not found (Debian: libegl-dev libgles-dev)")
  endif()
  add_subdirectory(backends/gles)
endif()
