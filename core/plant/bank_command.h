#pragma once
// Bank-angle commands as functions of time: what guidance hands the plant.

#include <vector>

namespace corridor::plant {

// A piecewise-linear bank command sigma_c(t) through (time_s, bank_deg)
// breakpoints, held constant before the first and after the last. A single
// breakpoint is a constant command. Times must increase strictly.
class BankCommand {
 public:
  BankCommand() = default;
  static BankCommand Constant(double bank_deg);
  // Throws ApiError unless times strictly increase and the sizes match and are >= 1.
  BankCommand(std::vector<double> time_s, std::vector<double> bank_deg);

  struct Value {
    double bank_deg;
    double rate_deg_s;  // slope of the command (0 outside the breakpoints)
  };
  // Command at time `time_s`. At a breakpoint the slope is the one that
  // follows it (right derivative).
  Value Evaluate(double time_s) const;
  // The first breakpoint strictly after `time_s`, or +infinity.
  double NextBreakpointAfter(double time_s) const;

  const std::vector<double>& time_s() const { return time_s_; }
  const std::vector<double>& bank_deg() const { return bank_deg_; }

 private:
  std::vector<double> time_s_{0.0};
  std::vector<double> bank_deg_{0.0};
};

}  // namespace corridor::plant
