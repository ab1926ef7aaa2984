#pragma once
// Reads a text file line by line in large chunks, without holding the file in memory: strips a
// UTF-8 byte-order mark and CR of CRLF endings, numbers lines from 1, and reports a line longer
// than the buffer as too long instead of growing without bound.

#include <cstdio>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "imutrace/diagnostic.hpp"

namespace imutrace::detail {

class LineReader {
 public:
  static constexpr std::size_t kMaxLineBytes = std::size_t{1} << 20;

  struct Line {
    std::string_view text;  ///< without the line ending; valid until the next call
    std::size_t number = 0;
    bool too_long = false;  ///< the line exceeded kMaxLineBytes; `text` is empty
  };

  static Expected<LineReader> open(const std::string& path);

  /// The next line, or false at the end of the file.
  bool next(Line& line);
  [[nodiscard]] bool readError() const { return read_error_; }

 private:
  struct Closer {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  explicit LineReader(std::FILE* f) : file_(f), buffer_(kMaxLineBytes) {}
  bool refill();

  std::unique_ptr<std::FILE, Closer> file_;
  std::vector<char> buffer_;
  std::size_t begin_ = 0, end_ = 0;
  std::size_t line_number_ = 0;
  bool eof_ = false;
  bool read_error_ = false;
};

}  // namespace imutrace::detail
