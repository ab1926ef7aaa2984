#include "line_reader.hpp"

#include <cerrno>
#include <cstring>

namespace imutrace::detail {

Expected<LineReader> LineReader::open(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return Diagnostic{path, 0, std::string("cannot open: ") + std::strerror(errno)};
  return LineReader(f);
}

bool LineReader::refill() {
  if (begin_ > 0) {
    std::memmove(buffer_.data(), buffer_.data() + begin_, end_ - begin_);
    end_ -= begin_;
    begin_ = 0;
  }
  if (eof_ || end_ == buffer_.size()) return false;
  const std::size_t got = std::fread(buffer_.data() + end_, 1, buffer_.size() - end_, file_.get());
  if (got == 0) {
    eof_ = true;
    read_error_ = std::ferror(file_.get()) != 0;
    return false;
  }
  end_ += got;
  return true;
}

bool LineReader::next(Line& line) {
  line.too_long = false;
  for (;;) {
    const char* start = buffer_.data() + begin_;
    const auto* newline = static_cast<const char*>(std::memchr(start, '\n', end_ - begin_));
    if (newline != nullptr || (eof_ && begin_ < end_)) {
      const std::size_t length = newline != nullptr ? static_cast<std::size_t>(newline - start) : end_ - begin_;
      begin_ += length + (newline != nullptr ? 1 : 0);
      std::string_view text(start, length);
      if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
      if (++line_number_ == 1 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
      line.text = text;
      line.number = line_number_;
      return true;
    }
    if (eof_) return false;
    if (begin_ == 0 && end_ == buffer_.size()) {
      // No line ending within the whole buffer: skip to the next one and report the line.
      line.too_long = true;
      line.text = {};
      line.number = ++line_number_;
      for (;;) {
        begin_ = end_ = 0;
        if (!refill()) break;
        const auto* nl = static_cast<const char*>(std::memchr(buffer_.data(), '\n', end_));
        if (nl != nullptr) {
          begin_ = static_cast<std::size_t>(nl - buffer_.data()) + 1;
          break;
        }
      }
      return true;
    }
    refill();
  }
}

}  // namespace imutrace::detail
