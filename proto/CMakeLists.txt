# The contract: scene schema and wire messages, compiled at build time.
file(GLOB PROTO_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.proto)
add_library(cosim_proto STATIC ${PROTO_FILES})
protobuf_generate(TARGET cosim_proto LANGUAGE cpp
                  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
                  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
target_include_directories(cosim_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(cosim_proto PUBLIC protobuf::libprotobuf)
# Generated code is not ours to warn about.
target_compile_options(cosim_proto PRIVATE -w)
set_target_properties(cosim_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)
