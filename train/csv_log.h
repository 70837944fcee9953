// Append-friendly CSV log of per-epoch metrics (RFC 4180 quoting, '\n' line ends).
//
// The header is written once, when the file is new or empty. Reopening an existing log appends to
// it: the header must match the columns given (else voxgrasp::Error naming both), and a last line
// cut off by an interrupted run (no final newline) is dropped. Every row is flushed, so a crash
// loses at most the row being written. On resume from a checkpoint at epoch k, drop_rows_after
// ("epoch", k) removes the rows a later, lost part of the run had written.
//
//   CsvLog log(run_dir + "/metrics.csv", {"epoch", "train_loss", "val_loss", "val_f1"});
//   log.row().set("epoch", epoch).set("train_loss", tl).set("val_loss", vl).set("val_f1", f1).write();
#pragma once

#include <cstdint>
#include <fstream>
#include <string>
#include <variant>
#include <vector>

namespace voxgrasp {

using CsvValue = std::variant<std::monostate, std::int64_t, double, std::string>;  // monostate: empty

class CsvLog {
 public:
  CsvLog(const std::string& path, std::vector<std::string> columns);

  // A row being filled; columns left unset are written empty.
  class Row {
   public:
    Row& set(const std::string& column, double value);
    Row& set(const std::string& column, int value) { return set(column, std::int64_t{value}); }
    Row& set(const std::string& column, std::int64_t value);
    Row& set(const std::string& column, const std::string& value);
    Row& set(const std::string& column, const char* value) { return set(column, std::string(value)); }
    void write();  // appends and flushes

   private:
    friend class CsvLog;
    explicit Row(CsvLog* log);
    CsvLog* log_;
    std::vector<CsvValue> values_;
  };

  Row row() { return Row(this); }
  // Appends values in column order (size must equal the number of columns) and flushes.
  void write(const std::vector<CsvValue>& values);
  // Keeps only the data rows whose `column` parses as a number <= value (resume from a checkpoint).
  void drop_rows_after(const std::string& column, double value);

  const std::string& path() const { return path_; }
  const std::vector<std::string>& columns() const { return columns_; }
  int rows_written() const { return rows_written_; }  // by this object

 private:
  int column_index(const std::string& name) const;
  void open_for_append();
  std::string path_;
  std::vector<std::string> columns_;
  std::ofstream out_;
  int rows_written_ = 0;
};

// A parsed CSV file: header and rows of fields (quotes removed).
struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  // Values of a column as numbers; empty or non-numeric fields become NaN. Throws for an unknown column.
  std::vector<double> numbers(const std::string& column) const;
  bool has(const std::string& column) const;
};
CsvTable read_csv(const std::string& path);

// One CSV line (no newline) with RFC 4180 quoting of fields that need it.
std::string csv_line(const std::vector<std::string>& fields);
// Splits one CSV line into fields.
std::vector<std::string> split_csv_line(const std::string& line);

}  // namespace voxgrasp
