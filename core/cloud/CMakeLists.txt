asbuilt_module(cloud DEPS asbuilt::common Eigen3::Eigen)
