# The HTTP gateway inside asbuiltd: REST/JSON and gRPC-web forwarded to the
# gRPC services over a channel (one code path), CORS, /healthz, /metrics and
# the static dashboard folder.
#
# Debian's cpp-httplib is a compiled library whose header changes its class
# layouts with CPPHTTPLIB_OPENSSL/ZLIB/BROTLI_SUPPORT. The pkg-config target
# carries exactly the defines the library was built with; it is linked
# PRIVATE (and to the tests, which include httplib.h too), and no public
# header here includes httplib.h, so no other target can see a different
# layout (no ODR trouble).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(OpenSSL 3 REQUIRED)

asbuilt_module(server_gateway
  DEPS asbuilt::proto asbuilt::common asbuilt::server_api
  PRIVATE_DEPS PkgConfig::CPP_HTTPLIB OpenSSL::SSL OpenSSL::Crypto nlohmann_json::nlohmann_json spdlog::spdlog
  TEST_DEPS PkgConfig::CPP_HTTPLIB OpenSSL::SSL OpenSSL::Crypto nlohmann_json::nlohmann_json)

# The end-to-end tests against the real services need app::ServiceStack
# (server/app, configured before this folder); without it they are left out.
if(TARGET asbuilt_server_gateway_tests)
  if(TARGET asbuilt_server_app)
    target_link_libraries(asbuilt_server_gateway_tests PRIVATE asbuilt::server_app asbuilt::server_storage
                          asbuilt::io asbuilt::cloud)
  else()
    set_source_files_properties(gateway_services_test.cpp PROPERTIES HEADER_FILE_ONLY ON)
  endif()
endif()
