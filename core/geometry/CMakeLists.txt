asbuilt_module(geometry DEPS asbuilt::cloud PRIVATE_DEPS nanoflann::nanoflann)
