// The coarse recording view's rule check (see coarse_record_view.hpp).
#include "becca/agent/coarse_record_view.hpp"

#include <stdexcept>
#include <string>

namespace becca::agent {

namespace {
constexpr std::int64_t kMaxCount = 2147483647;  // 2**31 - 1, the Python rule's bound
}

void CoarseRecordViewConfig::validate() const {
  if (min_support < 1 || min_support > kMaxCount)
    throw std::invalid_argument("coarse_record_view['min_support']: expected an int from 1 to 2,147,483,647, got " +
                                std::to_string(min_support));
  if (!(max_frequency >= 0.0 && max_frequency <= 1.0))
    throw std::invalid_argument("coarse_record_view['max_frequency']: expected a number in [0, 1], got " +
                                std::to_string(max_frequency));
  if (first_update < 1 || first_update > kMaxCount)
    throw std::invalid_argument("coarse_record_view['first_update']: expected an int from 1 to 2,147,483,647, got " +
                                std::to_string(first_update));
}

}  // namespace becca::agent
