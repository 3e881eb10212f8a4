#include "server/handlers/measure_handler.h"

#include <fmt/format.h>

#include <fstream>
#include <sstream>

#include "server/handlers/job_inputs.h"
#include "server/handlers/measure_cloud_input.h"
#include "server/handlers/measure_outputs.h"
#include "server/handlers/measure_params.h"

namespace asbuilt::handlers {
namespace {

Result<std::optional<MeasureDesign>> ReadDesign(jobs::JobContext& context, const v1::MeasureParams& params) {
  if (!params.has_design()) return std::optional<MeasureDesign>();
  auto input = ResolveJobInput(context.store(), context.blobs(), params.design(), "params.measure.design");
  if (!input.ok()) return input.error();
  std::ifstream in(input->path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  if (!in.good() && !in.eof()) return MakeError(ErrorCode::kIoError, DescribeInput(*input) + ": cannot be read");
  auto dims = ParseDesignDimensions(text.str(), DescribeInput(*input));
  if (!dims.ok()) return dims.error();
  MeasureDesign design;
  design.source = DescribeInput(*input);
  design.dimensions = std::move(*dims);
  design.tolerances = ToleranceTableFrom(params.tolerances());
  if (Status st = ValidateToleranceTable(design.tolerances); !st.ok()) return st.error();
  return std::optional<MeasureDesign>(std::move(design));
}

void Summarise(jobs::JobContext& context, const ComponentMeasurement& m, const std::optional<MeasureDesign>& design) {
  size_t open = 0;
  for (const auto& e : m.tree.edges()) open += e.open();
  (void)context.AddMessage(storage::MessageLevel::kInfo,
                           fmt::format("component: {} points; {} planes, {} lines, {} corners, {} edges ({} open); "
                                       "{} clutter regions",
                                       m.component.size(), m.tree.planes().size(), m.tree.lines().size(),
                                       m.tree.corners().size(), m.tree.edges().size(), open,
                                       m.segmentation.clutter_regions));
  for (const auto& reason : m.tree.partial_reasons()) {
    (void)context.AddMessage(storage::MessageLevel::kWarning, "partial measurement tree: " + reason);
  }
  if (!design) return;
  size_t passed = 0;
  for (const auto& c : design->checks) passed += c.pass;
  (void)context.AddMessage(passed == design->checks.size() ? storage::MessageLevel::kInfo
                                                           : storage::MessageLevel::kWarning,
                           fmt::format("design: {} of {} dimensions within tolerance ({})", passed,
                                       design->checks.size(), design->tolerances.standard));
}

}  // namespace

Status MeasureHandler::Run(jobs::JobContext& context) {
  auto request = ParseJobRequest(context.job());
  if (!request.ok()) return request.error();
  const v1::MeasureParams& params = request->params().measure();
  auto seeds = DualSeedsFrom(*request);
  if (!seeds.ok()) return seeds.error();
  auto input = ResolveJobInput(context.store(), context.blobs(), request->inputs(0), "inputs[0]");
  if (!input.ok()) return input.error();
  auto design = ReadDesign(context, params);
  if (!design.ok()) return design.error();
  const Progress& progress = context.progress();
  auto cloud = ReadInputCloud(*input, progress.Sub(0.0, 0.1));
  if (!cloud.ok()) return cloud.error();
  const MeasureOptions options = MeasureOptionsFrom(params, context.threads());
  Result<ComponentMeasurement> measured =
      *seeds ? MeasureComponent(*cloud, (*seeds)->ground, (*seeds)->component, options, progress.Sub(0.1, 0.85))
             : MeasureComponentCloud(std::move(*cloud), std::nullopt, options, progress.Sub(0.1, 0.85));
  if (!measured.ok()) return MakeError(measured.error().code, DescribeInput(*input) + ": " + measured.error().message);
  if (*design) (*design)->checks = CheckAgainstDesign(measured->dimensions, (*design)->dimensions, (*design)->tolerances);
  Summarise(context, *measured, *design);
  return WriteMeasureOutputs(context, *measured, *input, *design, progress.Sub(0.85, 1.0));
}

}  // namespace asbuilt::handlers
