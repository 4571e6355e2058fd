#include "core/plant/bank_command.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/common/error.h"

namespace corridor::plant {

BankCommand BankCommand::Constant(double bank_deg) { return BankCommand({0.0}, {bank_deg}); }

BankCommand::BankCommand(std::vector<double> time_s, std::vector<double> bank_deg)
    : time_s_(std::move(time_s)), bank_deg_(std::move(bank_deg)) {
  if (time_s_.empty() || time_s_.size() != bank_deg_.size()) {
    throw ApiError("BankCommand: needs at least one breakpoint and equal-length vectors");
  }
  for (std::size_t i = 1; i < time_s_.size(); ++i) {
    if (!(time_s_[i] > time_s_[i - 1])) {
      throw ApiError("BankCommand: breakpoint times must increase strictly");
    }
  }
  for (double b : bank_deg_) {
    if (!std::isfinite(b)) throw ApiError("BankCommand: bank angles must be finite");
  }
}

BankCommand::Value BankCommand::Evaluate(double time_s) const {
  if (time_s_.size() == 1 || time_s < time_s_.front()) return {bank_deg_.front(), 0.0};
  if (time_s >= time_s_.back()) return {bank_deg_.back(), 0.0};
  const auto it = std::upper_bound(time_s_.begin(), time_s_.end(), time_s);
  const std::size_t k = static_cast<std::size_t>(it - time_s_.begin()) - 1;
  const double slope = (bank_deg_[k + 1] - bank_deg_[k]) / (time_s_[k + 1] - time_s_[k]);
  return {bank_deg_[k] + slope * (time_s - time_s_[k]), slope};
}

double BankCommand::NextBreakpointAfter(double time_s) const {
  const auto it = std::upper_bound(time_s_.begin(), time_s_.end(), time_s);
  return it == time_s_.end() ? std::numeric_limits<double>::infinity() : *it;
}

}  // namespace corridor::plant
