# The PLY module holds the record decoder/encoder and ascii value helpers that
# both point-cloud formats share (see core/io/ply/point_record_decoder.h).
asbuilt_module(io_pcd DEPS asbuilt::io_base PRIVATE_DEPS asbuilt::io_ply)
