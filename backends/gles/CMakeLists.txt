# ohref-gles: the OpenHuman frame through OpenGL ES 3.0 (GLSL ES 3.00, WebGL 2's feature set),
# headless through EGL, diffed against ohref pass by pass (docs/gles.md). Built only when the
# top-level option OHREF_GLES is on (EGL and GLESv2 found).

# The shaders are backends/shaders/*, shared with the WebGL backend, embedded as string literals.
include(${CMAKE_SOURCE_DIR}/backends/shaders/shaders.cmake)
ohref_embed_shaders(${CMAKE_CURRENT_BINARY_DIR}/shaders_embedded.cpp)

add_library(ohref_gles STATIC
  draw_data.cpp egl_context.cpp gl_util.cpp gpu_scene.cpp gpu_ibl.cpp gles_frame.cpp ids_check.cpp probe.cpp webgl_export.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/shaders_embedded.cpp)
target_include_directories(ohref_gles PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(ohref_gles PRIVATE ${OHREF_WARNINGS} ${OHREF_FP_FLAGS})
target_link_libraries(ohref_gles PUBLIC ohref_verify ${OHREF_EGL_LIBRARY} ${OHREF_GLESV2_LIBRARY})

add_executable(ohref-gles main.cpp)
target_compile_options(ohref-gles PRIVATE ${OHREF_WARNINGS} ${OHREF_FP_FLAGS})
target_link_libraries(ohref-gles PRIVATE ohref_gles CLI11::CLI11)

add_executable(gles_tests gles_test.cpp gles_flat_test.cpp probe_test.cpp)
target_compile_options(gles_tests PRIVATE ${OHREF_WARNINGS} ${OHREF_FP_FLAGS})
target_link_libraries(gles_tests PRIVATE ohref_gles GTest::gtest_main)
target_compile_definitions(gles_tests PRIVATE OHREF_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  OHREF_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared")
gtest_discover_tests(gles_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "OHREF_CACHE_DIR=${OHREF_TEST_CACHE}")
