# The one schema (proto/crater/v1). Messages go into crater_proto, which the
# core links; the gRPC service stubs go into crater_service, which only the
# server and the clients link. Python stubs are generated into the Python
# package so that `import crater` works after `make build`.
set(CRATER_PROTO_DIR ${PROJECT_SOURCE_DIR}/proto)
set(CRATER_MESSAGE_PROTOS ${CRATER_PROTO_DIR}/crater/v1/job.proto)
set(CRATER_SERVICE_PROTOS ${CRATER_PROTO_DIR}/crater/v1/service.proto
                          ${CRATER_PROTO_DIR}/crater/v1/campaign.proto)
set(CRATER_PROTO_OUT ${CMAKE_BINARY_DIR}/generated)
file(MAKE_DIRECTORY ${CRATER_PROTO_OUT})

add_library(crater_proto STATIC ${CRATER_MESSAGE_PROTOS})
target_link_libraries(crater_proto PUBLIC protobuf::libprotobuf)
target_include_directories(crater_proto PUBLIC ${CRATER_PROTO_OUT})
protobuf_generate(TARGET crater_proto LANGUAGE cpp
  IMPORT_DIRS ${CRATER_PROTO_DIR} PROTOC_OUT_DIR ${CRATER_PROTO_OUT})

if(EXISTS ${CRATER_PROTO_DIR}/crater/v1/service.proto)
  add_library(crater_service STATIC ${CRATER_SERVICE_PROTOS})
  target_link_libraries(crater_service PUBLIC crater_proto gRPC::grpc++)
  protobuf_generate(TARGET crater_service LANGUAGE cpp
    IMPORT_DIRS ${CRATER_PROTO_DIR} PROTOC_OUT_DIR ${CRATER_PROTO_OUT})
  protobuf_generate(TARGET crater_service LANGUAGE grpc
    GENERATE_EXTENSIONS .grpc.pb.h .grpc.pb.cc
    PLUGIN protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
    IMPORT_DIRS ${CRATER_PROTO_DIR} PROTOC_OUT_DIR ${CRATER_PROTO_OUT})
endif()

# Python stubs, written beside the package sources (git-ignored).
set(CRATER_PY_OUT ${PROJECT_SOURCE_DIR}/client/python)
set(CRATER_PY_STAMP ${CMAKE_BINARY_DIR}/python_stubs.stamp)
file(GLOB CRATER_ALL_PROTOS ${CRATER_PROTO_DIR}/crater/v1/*.proto)
add_custom_command(
  OUTPUT ${CRATER_PY_STAMP}
  COMMAND protobuf::protoc -I ${CRATER_PROTO_DIR}
          --python_out=${CRATER_PY_OUT}
          --grpc_python_out=${CRATER_PY_OUT}
          --plugin=protoc-gen-grpc_python=/usr/bin/grpc_python_plugin
          ${CRATER_ALL_PROTOS}
  COMMAND ${CMAKE_COMMAND} -E touch ${CRATER_PY_OUT}/crater/v1/__init__.py
  COMMAND ${CMAKE_COMMAND} -E touch ${CRATER_PY_STAMP}
  DEPENDS ${CRATER_ALL_PROTOS}
  COMMENT "Generating Python stubs into client/python/crater/v1")
add_custom_target(crater_python_stubs ALL DEPENDS ${CRATER_PY_STAMP})
