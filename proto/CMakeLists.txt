# The AsBuilt API (asbuilt/v1/*.proto) as C++: protobuf messages and gRPC
# stubs generated into the build tree with Debian's protoc and
# grpc_cpp_plugin, compiled once into the static library asbuilt_proto.
# Include as "asbuilt/v1/jobs.pb.h" / "asbuilt/v1/jobs.grpc.pb.h"; the
# generated headers are heavy, so include them only where a message is used.
find_package(Protobuf REQUIRED)      # Debian ships no CMake config: module mode
find_package(gRPC CONFIG REQUIRED)

# Files defining messages only, and files that also define a service.
set(asbuilt_proto_messages common job_params)
set(asbuilt_proto_services datasets jobs artifacts health views)

set(proto_root "${CMAKE_CURRENT_SOURCE_DIR}")
set(gen_dir "${CMAKE_CURRENT_BINARY_DIR}/gen")
file(MAKE_DIRECTORY "${gen_dir}")

set(all_protos "")
foreach(name IN LISTS asbuilt_proto_messages asbuilt_proto_services)
  list(APPEND all_protos "${proto_root}/asbuilt/v1/${name}.proto")
endforeach()

set(generated "")
foreach(name IN LISTS asbuilt_proto_messages asbuilt_proto_services)
  set(src "${proto_root}/asbuilt/v1/${name}.proto")
  set(outputs "${gen_dir}/asbuilt/v1/${name}.pb.cc" "${gen_dir}/asbuilt/v1/${name}.pb.h")
  set(args --cpp_out=${gen_dir})
  if(name IN_LIST asbuilt_proto_services)
    list(APPEND outputs "${gen_dir}/asbuilt/v1/${name}.grpc.pb.cc" "${gen_dir}/asbuilt/v1/${name}.grpc.pb.h")
    list(APPEND args --grpc_out=${gen_dir} --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>)
  endif()
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND protobuf::protoc --proto_path=${proto_root} --proto_path=${Protobuf_INCLUDE_DIRS}
            ${args} "${src}"
    # Any imported file may change what is generated; the set is small.
    DEPENDS ${all_protos} protobuf::protoc gRPC::grpc_cpp_plugin
    COMMENT "protoc asbuilt/v1/${name}.proto"
    VERBATIM)
  list(APPEND generated ${outputs})
endforeach()

add_library(asbuilt_proto STATIC ${generated})
add_library(asbuilt::proto ALIAS asbuilt_proto)
# SYSTEM: generated code is not ours to keep warning-free (no -Werror here,
# and none leaks into targets that include these headers).
target_include_directories(asbuilt_proto SYSTEM PUBLIC "${gen_dir}")
target_link_libraries(asbuilt_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
