# The `crater` CLI: `run` in-process, the other verbs talk to craterd.
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
file(GLOB CRATER_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(CRATER_CLI_SOURCES AND TARGET crater_service)
  add_executable(crater ${CRATER_CLI_SOURCES})
  target_compile_options(crater PRIVATE ${CRATER_WARNINGS})
  # Where `crater campaign report` finds the Python client that draws it.
  target_compile_definitions(crater PRIVATE CRATER_PYTHON_DIR="${PROJECT_SOURCE_DIR}/client/python")
  target_link_libraries(crater PRIVATE crater_core crater_service CLI11::CLI11 spdlog::spdlog
    OpenSSL::Crypto Threads::Threads)
endif()
