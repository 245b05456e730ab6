// hpp_frob_design: FROB filter selection after the paper's Algorithm 1 (SPEC §7, first part).
//
// Demo model: the nominal asset + plant dynamics are one first-order lag
//   G(s) = G_n(s) = 1/(τ s + 1)   (D·C_A1 = 1, so C_A2·G_A = G),
// the plant PI C_p = Kp + Ki/s is tuned on G for the requested closed-loop bandwidth and phase
// margin, and for n = 1..N the FROB filter Q_n(s) (Butterworth, cut-off ω_c) gives, with
// G_n = G (paper eqs. 11–12):
//   G_Pdy = C_A2 G_A (1 + Q C G_n) / (1 + Q C G_n − Q C G + C G) = G (1 + Q C G)/(1 + C G)
//   G_ny  = −(1 − Q) C G / (1 + C G)
// "no FROB" is Q = 0 (the plant controller then counteracts the frequency response).
// Figures of merit on a log grid 1e-3..1e3 rad/s:
//   acceptance band   = highest ω up to which |G_Pdy / (C_A2 G_A)| stays within ±1 dB
//                       (frequency response accepted as if no plant loop acted on it);
//   |G_Pdy| ±1 dB band = highest ω up to which |G_Pdy| itself stays within ±1 dB of 1
//                       (also limited by the asset lag);
//   noise band        = highest ω up to which |G_ny| <= −20 dB (measurement noise attenuated).
// Algorithm 1: start at n = 1, go to n + 1 while both the acceptance band and the noise band
// of n + 1 are wider than those of n (by more than 1 %).
// Analysis is continuous-time; the FROB runs discretised at --period-s, so ω_c < π/period_s
// is enforced.

#include <cmath>
#include <complex>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <numbers>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/lti/frob_filter.h"
#include "core/lti/pi_tuning.h"
#include "core/lti/transfer_function.h"

namespace {

using cd = std::complex<double>;

struct Curves {
  std::vector<cd> gpdy;
  std::vector<cd> gny;
};

struct Merit {
  double acceptance_rad_s = 0.0;
  double gpdy_abs_rad_s = 0.0;
  double noise_rad_s = 0.0;
  double gny_peak_db = -1e300;
};

double Db(cd v) { return 20.0 * std::log10(std::abs(v)); }

// q == nullptr: no FROB.
Curves Evaluate(const hpp::TransferFunction& g, const hpp::TransferFunction& c, const hpp::TransferFunction* q,
                const std::vector<double>& w) {
  Curves out;
  for (double wi : w) {
    const cd gv = g.FreqResponse(wi), cv = c.FreqResponse(wi);
    const cd qv = q != nullptr ? q->FreqResponse(wi) : cd(0.0);
    const cd den = 1.0 + qv * cv * gv - qv * cv * gv + cv * gv;  // G_n = G
    out.gpdy.push_back(gv * (1.0 + qv * cv * gv) / den);
    out.gny.push_back(-(1.0 - qv) * cv * gv / den);
  }
  return out;
}

Merit Measure(const hpp::TransferFunction& g, const Curves& k, const std::vector<double>& w) {
  Merit m;
  bool acc = true, abs_ok = true, noise = true;
  for (std::size_t i = 0; i < w.size(); ++i) {
    acc = acc && std::abs(Db(k.gpdy[i] / g.FreqResponse(w[i]))) <= 1.0;
    abs_ok = abs_ok && std::abs(Db(k.gpdy[i])) <= 1.0;
    noise = noise && Db(k.gny[i]) <= -20.0;
    if (acc) m.acceptance_rad_s = w[i];
    if (abs_ok) m.gpdy_abs_rad_s = w[i];
    if (noise) m.noise_rad_s = w[i];
    m.gny_peak_db = std::max(m.gny_peak_db, Db(k.gny[i]));
  }
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"FROB filter design (paper Algorithm 1) on a first-order nominal plant: tunes the plant PI, "
               "compares Q_1..Q_N via |G_Pdy| and |G_ny| and picks the filter order."};
  int order_max = 5;
  double omega_c = 20.0, period_s = 0.1, tau_s = 0.2;
  hpp::PiTuningTargets targets;
  std::string csv_path;
  app.add_option("--order-max", order_max, "highest filter order tried (1..5)")->capture_default_str();
  app.add_option("--omega-c", omega_c, "FROB cut-off omega_c [rad/s]")->capture_default_str();
  app.add_option("--period-s", period_s, "controller period [s] (omega_c must be < pi/period)")->capture_default_str();
  app.add_option("--plant-tau-s", tau_s, "time constant of the first-order nominal asset+plant model [s]")
      ->capture_default_str();
  app.add_option("--bw-hz", targets.bandwidth_hz, "target closed-loop -3 dB bandwidth of the plant PI loop [Hz]")
      ->capture_default_str();
  app.add_option("--pm-deg", targets.phase_margin_deg, "target phase margin of the plant PI loop [deg]")
      ->capture_default_str();
  app.add_option("--csv", csv_path, "write Bode data (|G_Pdy|, |G_ny| per order) to this CSV file");
  CLI11_PARSE(app, argc, argv);

  try {
    if (order_max < hpp::kFrobMinOrder || order_max > hpp::kFrobMaxOrder) {
      throw std::invalid_argument("--order-max must be in [1, 5], got " + std::to_string(order_max));
    }
    hpp::CheckFrobCutoff(omega_c, period_s);
    const hpp::TransferFunction g = hpp::TransferFunction::FirstOrderLag(tau_s);

    std::printf("Nominal plant G(s) = 1/(%.4g s + 1); FROB cut-off omega_c = %.4g rad/s (< pi/T = %.4g rad/s)\n\n",
                tau_s, omega_c, std::numbers::pi / period_s);
    const hpp::PiTuningResult pi = hpp::TunePi(g, targets);
    std::printf("PI tuning (targets: closed-loop bandwidth %.4g Hz, phase margin %.4g deg)\n", targets.bandwidth_hz,
                targets.phase_margin_deg);
    std::printf("  Kp = %.6g, Ki = %.6g 1/s, crossover %.4g rad/s, achieved bandwidth %.4g Hz, PM %.4g deg\n",
                pi.kp, pi.ki, pi.crossover_rad_s, pi.bandwidth_hz, pi.phase_margin_deg);
    std::printf("  %s: %s\n\n", pi.feasible ? "feasible" : "NOT FEASIBLE", pi.message.c_str());
    if (pi.kp <= 0.0) {
      std::fprintf(stderr, "hpp_frob_design: no usable PI gains, stopping\n");
      return 1;
    }
    const hpp::TransferFunction c = hpp::MakePi(pi.kp, pi.ki);

    const std::vector<double> grid = hpp::LogSpace(1e-3, 1e3, 601);
    const std::vector<double> probe = {0.1, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 30.0};
    std::vector<hpp::TransferFunction> filters;
    std::vector<Curves> curves{Evaluate(g, c, nullptr, grid)};
    std::vector<Curves> probes{Evaluate(g, c, nullptr, probe)};
    std::vector<Merit> merits{Measure(g, curves[0], grid)};
    std::printf("FROB filters Q_n(s) = (1 + sum_{m<n} f_m s^m)/(1 + sum_{m<=n} f_m s^m)\n");
    for (int n = 1; n <= order_max; ++n) {
      filters.push_back(hpp::MakeFrobFilter(n, omega_c));
      std::printf("  n=%d:", n);
      for (int m = 1; m <= n; ++m) std::printf("  f_%d = %.6g", m, filters.back().den().coeff(static_cast<std::size_t>(m)));
      std::printf("\n");
      curves.push_back(Evaluate(g, c, &filters.back(), grid));
      probes.push_back(Evaluate(g, c, &filters.back(), probe));
      merits.push_back(Measure(g, curves.back(), grid));
    }

    auto label = [](std::size_t i) { return i == 0 ? std::string("none") : "n=" + std::to_string(i); };
    std::printf("\n|G_Pdy| [dB] (ideal acceptance is |C_A2 G_A| = |G|)\n  %-10s", "w [rad/s]");
    for (double w : probe) std::printf("%9.3g", w);
    std::printf("\n  %-10s", "|G|");
    for (double w : probe) std::printf("%9.2f", Db(g.FreqResponse(w)));
    for (std::size_t i = 0; i < probes.size(); ++i) {
      std::printf("\n  %-10s", label(i).c_str());
      for (const cd& v : probes[i].gpdy) std::printf("%9.2f", Db(v));
    }
    std::printf("\n\n|G_ny| [dB]\n  %-10s", "w [rad/s]");
    for (double w : probe) std::printf("%9.3g", w);
    for (std::size_t i = 0; i < probes.size(); ++i) {
      std::printf("\n  %-10s", label(i).c_str());
      for (const cd& v : probes[i].gny) std::printf("%9.2f", Db(v));
    }
    std::printf("\n\nFigures of merit [rad/s] (bands are measured from 1e-3 rad/s upward)\n");
    std::printf("  %-6s %18s %18s %18s %16s\n", "filter", "acceptance(+-1dB)", "|G_Pdy| +-1dB of 1", "noise(<=-20dB)",
                "peak|G_ny| dB");
    for (std::size_t i = 0; i < merits.size(); ++i) {
      std::printf("  %-6s %18.4g %18.4g %18.4g %16.2f\n", label(i).c_str(), merits[i].acceptance_rad_s,
                  merits[i].gpdy_abs_rad_s, merits[i].noise_rad_s, merits[i].gny_peak_db);
    }

    int chosen = 1;
    while (chosen < order_max) {
      const Merit& now = merits[static_cast<std::size_t>(chosen)];
      const Merit& next = merits[static_cast<std::size_t>(chosen) + 1];
      if (next.acceptance_rad_s > 1.01 * now.acceptance_rad_s && next.noise_rad_s > 1.01 * now.noise_rad_s) {
        ++chosen;
      } else {
        break;
      }
    }
    std::printf("\nAlgorithm 1: n = %d (order %d %s)\n", chosen, chosen + 1,
                chosen < order_max ? "does not widen both the acceptance and the noise band by > 1 %"
                                   : "is the --order-max limit");

    if (!csv_path.empty()) {
      std::ofstream csv(csv_path);
      if (!csv) throw std::runtime_error("cannot open --csv file " + csv_path);
      csv << "omega_rad_s,f_hz,g_mag_db";
      for (std::size_t i = 0; i < curves.size(); ++i) {
        const std::string l = i == 0 ? "none" : "n" + std::to_string(i);
        csv << ",gpdy_mag_db_" << l << ",gpdy_phase_deg_" << l << ",gny_mag_db_" << l;
      }
      csv << "\n";
      std::vector<hpp::BodeData> pd, ny;
      for (const Curves& k : curves) {
        pd.push_back(hpp::MakeBode(grid, k.gpdy));
        ny.push_back(hpp::MakeBode(grid, k.gny));
      }
      for (std::size_t j = 0; j < grid.size(); ++j) {
        csv << grid[j] << "," << grid[j] / (2.0 * std::numbers::pi) << "," << Db(g.FreqResponse(grid[j]));
        for (std::size_t i = 0; i < curves.size(); ++i) {
          csv << "," << pd[i].mag_db[j] << "," << pd[i].phase_deg[j] << "," << ny[i].mag_db[j];
        }
        csv << "\n";
      }
      std::printf("Bode data written to %s (%zu rows)\n", csv_path.c_str(), grid.size());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hpp_frob_design: %s\n", e.what());
    return 2;
  }
  return 0;
}
