#include "train/csv_log.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <sstream>

#include "core/error.h"

namespace voxgrasp {

namespace fs = std::filesystem;

// ---- lines ----

std::string csv_line(const std::vector<std::string>& fields) {
  std::string line;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const std::string& f = fields[i];
    VG_CHECK(f.find_first_of("\r\n") == std::string::npos,
             "csv_line: field " << i << " contains a line break: '" << f << "'");
    if (i > 0) line += ',';
    if (f.find_first_of(",\"") != std::string::npos || (!f.empty() && (f.front() == ' ' || f.back() == ' '))) {
      line += '"';
      for (char ch : f) {
        if (ch == '"') line += '"';
        line += ch;
      }
      line += '"';
    } else {
      line += f;
    }
  }
  return line;
}

std::vector<std::string> split_csv_line(const std::string& line_in) {
  std::string line = line_in;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  std::vector<std::string> fields;
  std::string cur;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char ch = line[i];
    if (quoted) {
      if (ch == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          cur += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        cur += ch;
      }
    } else if (ch == '"') {
      quoted = true;
    } else if (ch == ',') {
      fields.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  fields.push_back(cur);
  return fields;
}

namespace {

std::string format_value(const CsvValue& v) {
  if (std::holds_alternative<std::monostate>(v)) return "";
  if (const auto* i = std::get_if<std::int64_t>(&v)) return std::to_string(*i);
  if (const auto* s = std::get_if<std::string>(&v)) return *s;
  const double d = std::get<double>(v);
  if (std::isnan(d)) return "nan";
  if (std::isinf(d)) return d > 0 ? "inf" : "-inf";
  // Shortest of 15..17 significant digits that reads back as the same double.
  char buf[40];
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, d);
    if (std::strtod(buf, nullptr) == d) break;
  }
  return buf;
}

// Reads the whole file; returns false when it does not exist.
bool slurp(const std::string& path, std::string* text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream os;
  os << in.rdbuf();
  *text = os.str();
  return true;
}

}  // namespace

// ---- the log ----

CsvLog::CsvLog(const std::string& path, std::vector<std::string> columns) : path_(path), columns_(std::move(columns)) {
  VG_CHECK(!columns_.empty(), "CsvLog: no columns for " << path_);
  for (std::size_t i = 0; i < columns_.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      VG_CHECK(columns_[i] != columns_[j], "CsvLog: column '" << columns_[i] << "' given twice");
  open_for_append();
}

void CsvLog::open_for_append() {
  const std::string header = csv_line(columns_);
  std::string text;
  bool write_header = true;
  if (slurp(path_, &text) && !text.empty()) {
    // Drop a partial last line (an interrupted write).
    if (text.back() != '\n') {
      const std::size_t cut = text.find_last_of('\n');
      const std::size_t keep = cut == std::string::npos ? 0 : cut + 1;
      fs::resize_file(path_, keep);
      text.resize(keep);
    }
    if (!text.empty()) {
      std::string first = text.substr(0, text.find('\n'));
      if (!first.empty() && first.back() == '\r') first.pop_back();
      VG_CHECK(first == header, "CsvLog: " << path_ << " has header '" << first << "', expected '" << header << "'");
      write_header = false;
    }
  } else {
    const fs::path parent = fs::path(path_).parent_path();
    if (!parent.empty()) fs::create_directories(parent);
  }
  out_.close();
  out_.clear();
  out_.open(path_, std::ios::out | std::ios::app | std::ios::binary);
  VG_CHECK(out_.good(), "CsvLog: cannot open " << path_ << " for appending");
  if (write_header) {
    out_ << header << '\n';
    out_.flush();
  }
}

int CsvLog::column_index(const std::string& name) const {
  for (std::size_t i = 0; i < columns_.size(); ++i)
    if (columns_[i] == name) return static_cast<int>(i);
  std::ostringstream os;
  for (std::size_t i = 0; i < columns_.size(); ++i) os << (i ? ", " : "") << columns_[i];
  VG_FAIL("CsvLog: unknown column '" << name << "' for " << path_ << " (columns: " << os.str() << ")");
}

void CsvLog::write(const std::vector<CsvValue>& values) {
  VG_CHECK(values.size() == columns_.size(),
           "CsvLog::write: " << values.size() << " values for " << columns_.size() << " columns");
  std::vector<std::string> fields;
  fields.reserve(values.size());
  for (const CsvValue& v : values) fields.push_back(format_value(v));
  out_ << csv_line(fields) << '\n';
  out_.flush();
  VG_CHECK(out_.good(), "CsvLog: writing to " << path_ << " failed");
  ++rows_written_;
}

void CsvLog::drop_rows_after(const std::string& column, double value) {
  const int c = column_index(column);
  out_.close();
  const CsvTable table = read_csv(path_);
  std::ofstream out(path_, std::ios::out | std::ios::trunc | std::ios::binary);
  VG_CHECK(out.good(), "CsvLog: cannot rewrite " << path_);
  out << csv_line(columns_) << '\n';
  for (const auto& row : table.rows) {
    if (static_cast<std::size_t>(c) < row.size()) {
      char* end = nullptr;
      const double v = std::strtod(row[static_cast<std::size_t>(c)].c_str(), &end);
      if (end != row[static_cast<std::size_t>(c)].c_str() && v > value) continue;
    }
    out << csv_line(row) << '\n';
  }
  out.close();
  open_for_append();
}

// ---- rows ----

CsvLog::Row::Row(CsvLog* log) : log_(log), values_(log->columns_.size()) {}

CsvLog::Row& CsvLog::Row::set(const std::string& column, double value) {
  values_[static_cast<std::size_t>(log_->column_index(column))] = value;
  return *this;
}
CsvLog::Row& CsvLog::Row::set(const std::string& column, std::int64_t value) {
  values_[static_cast<std::size_t>(log_->column_index(column))] = value;
  return *this;
}
CsvLog::Row& CsvLog::Row::set(const std::string& column, const std::string& value) {
  values_[static_cast<std::size_t>(log_->column_index(column))] = value;
  return *this;
}
void CsvLog::Row::write() { log_->write(values_); }

// ---- reading ----

CsvTable read_csv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  VG_CHECK(in.good(), "read_csv: cannot open " << path);
  CsvTable t;
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    if (first) {
      t.header = split_csv_line(line);
      first = false;
    } else if (!line.empty() && line != "\r") {
      t.rows.push_back(split_csv_line(line));
    }
  }
  VG_CHECK(!first, "read_csv: " << path << " is empty (no header)");
  return t;
}

bool CsvTable::has(const std::string& column) const {
  for (const auto& h : header)
    if (h == column) return true;
  return false;
}

std::vector<double> CsvTable::numbers(const std::string& column) const {
  std::size_t c = header.size();
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == column) c = i;
  VG_CHECK(c < header.size(), "CsvTable::numbers: no column '" << column << "'");
  std::vector<double> out;
  out.reserve(rows.size());
  for (const auto& row : rows) {
    double v = std::numeric_limits<double>::quiet_NaN();
    if (c < row.size() && !row[c].empty()) {
      char* end = nullptr;
      const double parsed = std::strtod(row[c].c_str(), &end);
      if (end != row[c].c_str() && *end == '\0') v = parsed;
    }
    out.push_back(v);
  }
  return out;
}

}  // namespace voxgrasp
