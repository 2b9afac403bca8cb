#pragma once
// Time series as CSV: a header row, then one row of numbers per sample, each number the shortest
// text that parses back to the same double. The file appears (atomically) only at finish(); until
// then the rows stream into a temporary file next to it.

#include <talus/core/error.hpp>
#include <talus/io/atomic_file.hpp>
#include <talus/io/number_format.hpp>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace talus::io {

/// Streams a CSV time series to `path`. Rows must have exactly one value per column.
/// Destroyed without finish(), the partial output is removed (or, for a resumable writer, kept for
/// resume()) and `path` is untouched.
class csv_writer {
public:
    csv_writer(const std::filesystem::path& path, std::vector<std::string> columns)
        : csv_writer(atomic_output_file(path), std::move(columns), true, 0) {}

    /// A writer whose rows go to "<path>.partial" and which can continue after a crash: store
    /// durable_size() and rows() in the checkpoint, then call resume().
    static csv_writer resumable(const std::filesystem::path& path, std::vector<std::string> columns) {
        return csv_writer(atomic_output_file::resumable(path), std::move(columns), true, 0);
    }
    /// Continues a resumable writer's partial file, cut back to `size` bytes holding `rows` rows.
    static csv_writer resume(const std::filesystem::path& path, std::vector<std::string> columns, std::uint64_t size,
                             std::size_t rows) {
        return csv_writer(atomic_output_file::resume(path, size), std::move(columns), false, rows);
    }

    const std::vector<std::string>& columns() const noexcept { return columns_; }
    std::size_t rows() const noexcept { return rows_; }
    const std::filesystem::path& path() const noexcept { return file_.path(); }

    /// Appends one row. Throws talus::invalid_parameter when the count does not match the header.
    void row(std::span<const double> values) {
        if (values.size() != columns_.size()) {
            throw invalid_parameter(
                file_.path().string() + ": row",
                "has " + std::to_string(values.size()) + " values for " + std::to_string(columns_.size()) + " columns");
        }
        std::ostream& out = file_.stream();
        for (std::size_t c = 0; c < values.size(); ++c) {
            if (c) out << ',';
            write_number(out, values[c]);
        }
        out << '\n';
        ++rows_;
    }
    void row(std::initializer_list<double> values) { row(std::span<const double>(values.begin(), values.size())); }

    /// Pushes buffered rows to the temporary file, so that a crash loses at most the rows since.
    void flush() { file_.flush(); }
    /// Bytes safely on disk after flush + fsync (store with rows() in a checkpoint).
    std::uint64_t durable_size() { return file_.durable_size(); }
    /// Flushes, fsyncs and renames the series into place. Throws std::runtime_error on failure.
    void finish() { file_.commit(); }
    bool finished() const noexcept { return !file_.is_open(); }

private:
    csv_writer(atomic_output_file file, std::vector<std::string> columns, bool write_header, std::size_t rows)
        : file_(std::move(file)), columns_(std::move(columns)), rows_(rows) {
        if (columns_.empty()) throw invalid_parameter(file_.path().string() + ": columns", "needs at least one column");
        for (const auto& c : columns_) {
            if (c.empty() || c.find_first_of(",\"\n\r") != std::string::npos) {
                throw invalid_parameter(file_.path().string() + ": column '" + c + "'",
                                        "a column name must be non-empty, without commas, quotes or newlines");
            }
        }
        if (write_header) {
            std::ostream& out = file_.stream();
            for (std::size_t c = 0; c < columns_.size(); ++c) out << (c ? "," : "") << columns_[c];
            out << '\n';
        }
    }

    atomic_output_file file_;
    std::vector<std::string> columns_;
    std::size_t rows_ = 0;
};

/// Writes a whole table at once, atomically.
inline void write_csv(const std::filesystem::path& path, const std::vector<std::string>& columns,
                      const std::vector<std::vector<double>>& rows) {
    csv_writer w(path, columns);
    for (const auto& r : rows) w.row(std::span<const double>(r));
    w.finish();
}

/// A CSV table read back (for tests and post-processing): header and numeric rows.
struct csv_table {
    std::vector<std::string> columns;
    std::vector<std::vector<double>> rows;

    /// Index of a column by name; throws talus::invalid_parameter when absent.
    std::size_t column(const std::string& name) const {
        for (std::size_t c = 0; c < columns.size(); ++c) {
            if (columns[c] == name) return c;
        }
        throw invalid_parameter("column '" + name + "'", "not in the CSV header");
    }
};

/// Reads a numeric CSV with a header row. Throws talus::invalid_parameter naming file and line
/// for a missing header, a wrong number of fields, or a field that is not a number.
inline csv_table read_csv(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw invalid_parameter(path.string(), "cannot open the CSV file for reading");
    csv_table table;
    std::string line;
    std::size_t line_number = 0;
    const auto split = [](const std::string& s) {
        std::vector<std::string> fields;
        std::size_t start = 0;
        while (true) {
            const std::size_t comma = s.find(',', start);
            fields.push_back(s.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
            if (comma == std::string::npos) break;
            start = comma + 1;
        }
        return fields;
    };
    while (std::getline(in, line)) {
        ++line_number;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        const std::string where = path.string() + ":" + std::to_string(line_number);
        if (line_number == 1) {
            table.columns = split(line);
            if (line.empty()) throw invalid_parameter(where, "empty header row");
            continue;
        }
        if (line.empty()) continue;
        auto fields = split(line);
        if (fields.size() != table.columns.size()) {
            throw invalid_parameter(where, "has " + std::to_string(fields.size()) + " fields, the header " +
                                               std::to_string(table.columns.size()));
        }
        std::vector<double> values(fields.size());
        for (std::size_t c = 0; c < fields.size(); ++c) {
            if (!parse_number(fields[c], values[c])) {
                throw invalid_parameter(where, "field '" + table.columns[c] + "' is not a number: '" + fields[c] + "'");
            }
        }
        table.rows.push_back(std::move(values));
    }
    if (line_number == 0) throw invalid_parameter(path.string(), "empty file, no CSV header");
    return table;
}

}  // namespace talus::io
