# io/base: buffered reader/writer, options; one folder per format; io itself
# is the format-independent entry point (detection and dispatch).
add_subdirectory(base)
