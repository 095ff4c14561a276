#include "sim/runner/log_table.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

namespace spmtwin::sim {

void LogTable::Column(std::string_view name) {
  if (rows_ == 0) {
    if (std::find(columns_.begin(), columns_.end(), name) != columns_.end()) {
      throw std::logic_error(fmt::format("log.csv: two recorders write the column '{}'", name));
    }
    columns_.emplace_back(name);
    numbers_.push_back(std::numeric_limits<double>::quiet_NaN());
    texts_.emplace_back();
    is_text_.push_back(false);
    seen_at_.push_back(name.data());
  } else if (next_ < columns_.size() && name.data() == seen_at_[next_] &&
             name.size() == columns_[next_].size()) {
    // The same name from the same place as at the first tick: nothing to compare.
  } else if (next_ >= columns_.size() || columns_[next_] != name) {
    throw std::logic_error(
        fmt::format("log.csv: column {} of tick {} is '{}', the first tick had '{}'", next_ + 1,
                    rows_, name, next_ < columns_.size() ? columns_[next_] : "no more columns"));
  }
  ++next_;
}

void LogTable::Number(std::string_view column, double value) {
  Column(column);
  numbers_[next_ - 1] = value;
  csv_.Number(value);
}

void LogTable::Integer(std::string_view column, long long value) {
  Column(column);
  numbers_[next_ - 1] = static_cast<double>(value);
  csv_.Integer(value);
}

void LogTable::Text(std::string_view column, std::string_view value) {
  Column(column);
  texts_[next_ - 1].assign(value);
  is_text_[next_ - 1] = true;
  csv_.Text(value);
}

const std::string& LogTable::TextAt(std::size_t index) const {
  static const std::string kNone;
  return index < texts_.size() ? texts_[index] : kNone;
}

void LogTable::EndRow() {
  if (rows_ > 0 && next_ != columns_.size()) {
    throw std::logic_error(fmt::format("log.csv: tick {} has {} columns, the first tick had {}",
                                       rows_, next_, columns_.size()));
  }
  if (rows_ == 0) csv_.HeaderBeforeRow(columns_);
  csv_.EndRow();
  next_ = 0;
  ++rows_;
}

}  // namespace spmtwin::sim
