#include "core/lti/balance.h"

#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/lti/frob_filter.h"
#include "core/plant_control/nominal_models.h"

namespace hpp {
namespace {

using ::testing::HasSubstr;
using cd = std::complex<double>;

double Cond2(const Eigen::MatrixXd& m) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(m);
  const Eigen::VectorXd sv = svd.singularValues();
  return sv(0) / sv(sv.size() - 1);
}

// The companion form of the WPP's FROB product Q_5·G_n,WT (entries up to 3.2e10).
StateSpace WppCompanion() { return ToStateSpace(MakeFrobFilter(5, 20.0) * ReducedPlantModel(AssetKind::kWt)); }

TEST(BalanceTest, ScaleIsPowersOfTwoAndKeepsTransferFunction) {
  const StateSpace companion = WppCompanion();
  const Eigen::VectorXd d = BalancingScale(companion);
  ASSERT_EQ(d.size(), companion.order());
  for (Eigen::Index i = 0; i < d.size(); ++i) {
    int e = 0;
    EXPECT_EQ(std::frexp(d(i), &e), 0.5) << "d_" << i << " = " << d(i) << " is not a power of 2";
  }
  const StateSpace dut = ScaleStates(companion, d);
  // Exact similarity: the diagonal and the eigenvalues are untouched, the response equal up to
  // the rounding of the two complex solves.
  EXPECT_EQ(dut.a.diagonal(), companion.a.diagonal());
  EXPECT_EQ(dut.d, companion.d);
  for (const cd s : {cd(0.0, 0.5), cd(0.0, 20.0), cd(-3.0, 40.0), cd(0.0, 300.0)}) {
    EXPECT_LT(std::abs(dut.Eval(s) - companion.Eval(s)), 1e-9 * std::abs(companion.Eval(s))) << s;
  }
}

TEST(BalanceTest, RemovesTheCompanionFormsScaling) {
  // k·I − A at k = 2/T = 20: condition number 1.2e16 in the companion form, about 20 balanced
  // (measured); the Tustin formulas solve with this matrix.
  const StateSpace companion = WppCompanion();
  const Eigen::MatrixXd eye = Eigen::MatrixXd::Identity(companion.order(), companion.order());
  EXPECT_GT(Cond2(20.0 * eye - companion.a), 1e15);
  const StateSpace dut = Balance(companion);
  EXPECT_LT(Cond2(20.0 * eye - dut.a), 100.0);
  EXPECT_LT(dut.a.cwiseAbs().maxCoeff(), 1e3);
}

TEST(BalanceTest, BalancedInputIsLeftAlone) {
  // A realisation whose rows and columns already match is not scaled, and balancing is
  // idempotent (the Discretize(TransferFunction) path relies on both).
  StateSpace ss;
  ss.a = (Eigen::MatrixXd(2, 2) << -1.0, 1.0, -1.0, -1.0).finished();
  ss.b = (Eigen::MatrixXd(2, 1) << 1.0, 1.0).finished();
  ss.c = (Eigen::MatrixXd(1, 2) << 1.0, 1.0).finished();
  ss.d = Eigen::MatrixXd::Zero(1, 1);
  EXPECT_EQ(BalancingScale(ss), Eigen::VectorXd::Ones(2));
  const StateSpace once = Balance(WppCompanion());
  EXPECT_EQ(BalancingScale(once), Eigen::VectorXd::Ones(once.order()));
}

TEST(BalanceTest, BadInputThrows) {
  StateSpace ss = WppCompanion();
  ss.a(0, 1) = std::numeric_limits<double>::infinity();
  EXPECT_THAT([&] { (void)BalancingScale(ss); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("must be finite")));
  EXPECT_THAT([] { (void)ScaleStates(WppCompanion(), Eigen::VectorXd::Ones(3)); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("3 scale factors for order 8")));
}

}  // namespace
}  // namespace hpp
