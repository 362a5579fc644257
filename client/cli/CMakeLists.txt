# The `crater` CLI: `run` in-process, the other verbs talk to craterd.
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
file(GLOB CRATER_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# Study files (DESIGN §6) on their own, for the CLI and tests/fuzz's study harness.
list(REMOVE_ITEM CRATER_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/study.cpp)
add_library(crater_study STATIC study.cpp)
target_compile_options(crater_study PRIVATE ${CRATER_WARNINGS})
target_include_directories(crater_study PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(crater_study PUBLIC crater_scene)
if(CRATER_CLI_SOURCES AND TARGET crater_service)
  add_executable(crater ${CRATER_CLI_SOURCES})
  target_compile_options(crater PRIVATE ${CRATER_WARNINGS})
  # Where `crater campaign report` finds the Python client that draws it.
  target_compile_definitions(crater PRIVATE CRATER_PYTHON_DIR="${PROJECT_SOURCE_DIR}/client/python")
  target_link_libraries(crater PRIVATE crater_study crater_core crater_service CLI11::CLI11 spdlog::spdlog
    OpenSSL::Crypto Threads::Threads)
endif()
