# The job scheduler: a pool of workers that claim queued jobs from the
# metadata store, run the registered handler for the job's type, and record
# progress, messages, artifacts and the final state.
asbuilt_module(server_jobs DEPS asbuilt::server_storage asbuilt::common)
