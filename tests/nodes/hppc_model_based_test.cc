// Strategy #2 at the HPP level (hpp.strategy: model_based): the HPPC's model-based estimate is
// built from the FC settings it sends (hppc_node.h) and fed back. Once it was never computed, so
// model_based silently ran as "none". On the small plant, in process, with the 0.05 pu load step:
//   * the estimate tracks the assets' summed FC response (ground truth from their diagnostics),
//   * feeding it back removes most of the counteraction that "none" shows.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "launch/inprocess_run.h"

namespace hpp {
namespace {

nlohmann::json RunSmall(const std::string& strategy) {
  const Scenario sc = LoadScenario(std::string(HPP_LAUNCH_DIR) + "/benchmark_wpp_ess_small.yaml",
                                   {"duration_s=200", "events=[{at_s: 150, kind: load_step, pu: 0.05}]",
                                    "hpp.strategy=" + strategy});
  const std::string dir = ::testing::TempDir() + "/hppc_model_based_" + strategy;
  std::filesystem::remove_all(dir);
  return RunInProcess(sc, dir, {}).summary;
}

TEST(HppcModelBased, TheEstimateTracksTheAssetsResponseAndIsFedBack) {
  const nlohmann::json mb = RunSmall("model_based");
  const nlohmann::json none = RunSmall("none");
  const double response_peak = mb["ffr_peak_mw"].get<double>() + mb["fcr_peak_mw"].get<double>();
  ASSERT_GT(response_peak, 0.5);  // the step activates FFR and FCR (else nothing to estimate)
  // An estimate of 0 would miss by the RMS of the response itself, a sizeable part of its peak.
  const double rmse = mb["model_rmse_mw"]["HPPC"].get<double>();
  EXPECT_LT(rmse, 0.02 * response_peak) << "HPPC model-based RMSE " << rmse << " MW, response peak " << response_peak;
  // Diagnostics carry the estimate whatever the strategy: the same value without feedback.
  EXPECT_LT(none["model_rmse_mw"]["HPPC"].get<double>(), 0.02 * response_peak);
  // Fed back, it keeps the HPPC from counteracting the FC response (none: counteracts).
  const double c_mb = mb["counteraction_mwh"]["HPPC"].get<double>();
  const double c_none = none["counteraction_mwh"]["HPPC"].get<double>();
  EXPECT_LT(c_mb, 0.2 * c_none) << "counteraction model_based " << c_mb << " MWh, none " << c_none << " MWh";
}

}  // namespace
}  // namespace hpp
