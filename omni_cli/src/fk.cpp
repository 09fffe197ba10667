// `omni fk W1 W2 W3 W4` (or `omni fk -`): the least-squares body twist for
// four wheel speeds.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "omni_cli/report.hpp"
#include "omni_config/args.hpp"
#include "omni_config/help_text.hpp"
#include "options.hpp"
#include "wheel_kinematics.hpp"

namespace omni {
namespace cli {
namespace {

constexpr const char* kFkUsage =
    "usage: omni fk W1 W2 W3 W4 [--json] [--config FILE]\n"
    "       omni fk - [--json] [--config FILE]\n\n"
    "Least-squares body twist for four wheel speeds [rad/s] (wheel order as in omni ik).\n"
    "With '-' the speeds are read from standard input: four numbers, or the output of\n"
    "'omni ik ... --json' (so that 'omni ik VX VY WZ --json | omni fk - --json' gives the\n"
    "twist back; JSON numbers are printed so that they read back to the same double).\n"
    "\n"
    "options:\n"
    "  --json                 one JSON object: the twist vx [m/s], vy [m/s], wz [rad/s]\n"
    "  --config FILE          robot.yaml for R [m], d [m] (default <config>/robot.yaml)\n";

/// Least-squares twist computed in long double and rounded once, so that the
/// wheel speeds printed by `omni ik` give back the twist it was asked for
/// (the double product J+ w is off by an ulp: 0.25 came back as 0.25000000000000006).
Twist2 forwardRounded(const OmniKinematics<4>& kin, const WheelVector<4>& w) {
  using Mat43 = Eigen::Matrix<long double, 4, 3>;
  const Mat43 j = kin.ikMatrix().cast<long double>();
  const Eigen::Matrix<long double, 3, 3> normal = j.transpose() * j;
  const Eigen::Matrix<long double, 3, 1> t =
      normal.inverse() * (j.transpose() * w.cast<long double>());
  return Twist2{static_cast<double>(t[0]), static_cast<double>(t[1]), static_cast<double>(t[2])};
}

/// Standard input, at most 64 kB.
std::string readStdin() {
  std::string text;
  char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, stdin)) > 0) {
    text.append(buf, n);
    if (text.size() > 65536) throw UsageError("fk -: standard input is longer than 64 kB");
  }
  return text;
}

/// The four wheel speeds of `omni fk -`: standard input holding either the
/// JSON of `omni ik --json` (its wheel_speeds_rad_s) or four numbers.
WheelVector<4> wheelSpeedsFromStdin() {
  std::string text = readStdin();
  const std::string key = "\"wheel_speeds_rad_s\"";
  const auto k = text.find(key);
  if (k != std::string::npos) {
    const auto open = text.find('[', k);
    const auto close = open == std::string::npos ? open : text.find(']', open);
    if (close == std::string::npos)
      throw UsageError("fk -: no list after " + key + " on standard input");
    text = text.substr(open + 1, close - open - 1);
  }
  for (char& c : text) {
    if (c == ',') c = ' ';
  }
  std::istringstream in(text);
  std::vector<std::string> words;
  std::string w;
  while (in >> w) words.push_back(w);
  if (words.size() != 4) {
    throw UsageError(
        "fk -: expected four wheel speeds (or the JSON of omni ik --json) on standard input, got " +
        std::to_string(words.size()) + " values");
  }
  WheelVector<4> v;
  for (int i = 0; i < 4; ++i)
    v[i] = Args::number("W" + std::to_string(i + 1), words[static_cast<std::size_t>(i)]);
  return v;
}

}  // namespace

int cmdFk(int argc, char** argv) {
  const Args a(argc, argv, 2, {"help", "json"}, {"config"});
  if (printedHelp(a, kFkUsage, {config::kExitOk, config::kExitUsage})) return 0;
  WheelVector<4> w;
  if (a.positional().size() == 1 && a.positional()[0] == "-") {
    w = wheelSpeedsFromStdin();
  } else if (a.positional().size() == 4) {
    for (int i = 0; i < 4; ++i) w[i] = Args::number("W" + std::to_string(i + 1), a.positional()[i]);
  } else {
    throw UsageError("expected W1 W2 W3 W4 (rad/s), or - to read them from standard input");
  }
  const OmniKinematics<4> kin = kinematicsFor(wheelGeometry(a));
  const Twist2 t = forwardRounded(kin, w);
  const WheelVector<4> r = kin.residual(w);
  if (a.flag("json")) {
    std::cout << "{\"vx_m_s\": " << jsonNumber(t.vx_m_s) << ", \"vy_m_s\": " << jsonNumber(t.vy_m_s)
              << ", \"wz_rad_s\": " << jsonNumber(t.wz_rad_s) << "}\n";
    return 0;
  }
  std::printf("twist: vx %.5f m/s, vy %.5f m/s, wz %.5f rad/s\n", t.vx_m_s, t.vy_m_s, t.wz_rad_s);
  std::printf("least-squares residual (wheels disagreeing): %.2e rad/s rms\n",
              std::sqrt(r.squaredNorm() / 4.0));
  return 0;
}

}  // namespace cli
}  // namespace omni
