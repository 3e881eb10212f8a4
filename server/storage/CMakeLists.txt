# Durable storage of the job server: data directory, content-addressed blobs,
# resumable upload staging and the metadata store (interface + SQLite/WAL).
find_package(SQLite3 REQUIRED)
find_package(OpenSSL REQUIRED)
asbuilt_module(server_storage DEPS asbuilt::common PRIVATE_DEPS SQLite::SQLite3 OpenSSL::Crypto)
