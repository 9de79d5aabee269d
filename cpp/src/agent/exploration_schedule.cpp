// The exploration schedule (see exploration_schedule.hpp for the rule and its source).
#include "becca/agent/exploration_schedule.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace becca::agent {

namespace {

// A double as Python's repr writes it: the fewest significant digits that read back to the
// same value, in fixed notation when the decimal exponent is in [-4, 15] (with ".0" on whole
// numbers), else as d.ddde+XX.
std::string python_repr(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  const std::string sign = std::signbit(value) ? "-" : "";
  value = std::fabs(value);
  if (value == 0.0) return sign + "0.0";
  // std::to_chars without a precision gives the shortest digits that read back to the value
  // (the closest such, as Python's repr does).
  char buffer[40];
  const auto written = std::to_chars(buffer, buffer + sizeof buffer - 1, value, std::chars_format::scientific);
  *written.ptr = '\0';
  const std::string text = buffer;  // d[.ddd]e[+-]XX
  const std::size_t e = text.find('e');
  std::string digits = text.substr(0, e);
  digits.erase(std::remove(digits.begin(), digits.end(), '.'), digits.end());
  while (digits.size() > 1 && digits.back() == '0') digits.pop_back();
  const int exponent = std::stoi(text.substr(e + 1));
  const int point = exponent + 1;  // digits before the decimal point
  const auto n = static_cast<int>(digits.size());
  if (exponent >= -4 && exponent <= 15) {
    if (point <= 0) return sign + "0." + std::string(static_cast<std::size_t>(-point), '0') + digits;
    if (point >= n) return sign + digits + std::string(static_cast<std::size_t>(point - n), '0') + ".0";
    return sign + digits.substr(0, static_cast<std::size_t>(point)) + "." + digits.substr(static_cast<std::size_t>(point));
  }
  std::snprintf(buffer, sizeof buffer, "e%c%02d", exponent < 0 ? '-' : '+', exponent < 0 ? -exponent : exponent);
  return sign + digits.substr(0, 1) + (n > 1 ? "." + digits.substr(1) : std::string()) + buffer;
}

void check_probability(const char* name, double value) {
  if (!(value >= 0.0 && value <= 1.0)) {
    throw std::invalid_argument(std::string("ExplorationSchedule.") + name +
                                ": expected a probability in [0, 1], got " + python_repr(value));
  }
}

}  // namespace

void ExplorationSchedule::validate() const {
  check_probability("start", start);
  check_probability("end", end);
  if (!(half_life > 0.0) || std::isinf(half_life)) {
    throw std::invalid_argument("ExplorationSchedule.half_life: expected a finite number of steps > 0, got " +
                                python_repr(half_life));
  }
}

double ExplorationSchedule::operator()(std::uint64_t step) const {
  if (start == end) return start;
  return end + (start - end) * std::pow(0.5, static_cast<double>(step) / half_life);
}

std::string ExplorationSchedule::repr() const {
  return "ExplorationSchedule(start=" + python_repr(start) + ", end=" + python_repr(end) +
         ", half_life=" + python_repr(half_life) + ")";
}

}  // namespace becca::agent
