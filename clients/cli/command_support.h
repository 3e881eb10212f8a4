// What the command implementations share: connecting with the global
// options and turning a failure or a job's outcome into output and an exit
// status.
#pragma once

#include <functional>
#include <string>

#include "asbuilt/v1/jobs.pb.h"
#include "clients/cli/client_connection.h"
#include "clients/cli/global_options.h"

namespace CLI {
class App;
}

namespace asbuilt::cli {

struct JobParamsFlags;

// Opens the connection and runs `body`; a failure to connect is reported
// like any other ("asbuilt: <CODE>: ...") with its exit status.
int WithConnection(const GlobalOptions& options, const std::function<int(ClientConnection&)>& body);

// The Job as JSON, or a summary on stdout (succeeded) / stderr (failed or
// cancelled); returns the exit status of the outcome.
int ReportJobOutcome(const v1::Job& job, bool json);
// The exit status of a final job; a failed or cancelled one is also
// reported on stderr ("asbuilt: job ID failed: <code>: <reason>").
int JobOutcomeExitCode(const v1::Job& job);

// --params, --seeds, --set, --priority, --name: shared by submit and run so
// both take the same parameters.
void AddJobParamsOptions(CLI::App& command, JobParamsFlags& flags);

}  // namespace asbuilt::cli
