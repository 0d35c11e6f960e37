// SPDX-License-Identifier: MIT
#include "core/ident/step_data.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>

#include "core/common/errors.h"

namespace cmg::core {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n\"");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n\"");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) cells.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

}  // namespace

void StepData::validate() const {
  if (t.size() != u.size() || t.size() != y.size())
    throw InputError(source + ": t, u and y have different lengths");
  if (t.size() < 8)
    throw InputError(source + ": a step test needs at least 8 samples, got " +
                     std::to_string(t.size()));
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (!std::isfinite(t[k]) || !std::isfinite(u[k]) || !std::isfinite(y[k]))
      throw InputError(source + ": sample " + std::to_string(k) + " is not finite");
    if (k > 0 && !(t[k] > t[k - 1]))
      throw InputError(source + ": time is not strictly increasing at sample " + std::to_string(k) +
                       " (t = " + std::to_string(t[k]) + ")");
  }
}

StepInfo locateStep(const StepData& data) {
  data.validate();
  StepInfo info;
  const std::size_t n = data.size();
  info.u0 = data.u.front();
  info.u1 = data.u.back();
  const double span = std::max({std::fabs(info.u0), std::fabs(info.u1), 1e-300});
  if (std::fabs(info.u1 - info.u0) <= 1e-9 * span)
    throw InputError(data.source + ": the input column has no step (first and last input are " +
                     std::to_string(info.u0) + ")");
  const double half = 0.5 * std::fabs(info.u1 - info.u0);
  info.index = n - 1;
  for (std::size_t k = 0; k < n; ++k) {
    if (std::fabs(data.u[k] - info.u0) > half) {
      info.index = k;
      break;
    }
  }
  info.tStep = data.t[info.index];
  if (info.index == 0) {
    info.y0 = data.y.front();
  } else {
    double sum = 0.0;
    for (std::size_t k = 0; k < info.index; ++k) sum += data.y[k];
    info.y0 = sum / static_cast<double>(info.index);
  }
  // The last 5 % average out measurement noise without reaching back into the transient of a
  // test that was recorded long enough to settle.
  const std::size_t tail = std::max<std::size_t>(1, n / 20);
  double sum = 0.0;
  for (std::size_t k = n - tail; k < n; ++k) sum += data.y[k];
  info.yFinal = sum / static_cast<double>(tail);
  return info;
}

namespace {

constexpr const char* kTrimmed = " \t\r\n\"";

std::string_view trimView(std::string_view s) {
  const auto b = s.find_first_not_of(kTrimmed);
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(kTrimmed);
  return s.substr(b, e - b + 1);
}

// The lines of a file, read in fixed chunks into one reused buffer: a view of each line (without
// its '\n'), valid until the next call. The former reader held the whole file (zero-filled,
// then copied into: tens of MB of fresh pages for a 1e6-row file); a chunk stays in cache.
// A line longer than the buffer grows it. Same lines as splitting the whole text on '\n': the
// last one may end without a newline; an empty file has none.
class ChunkedLines {
 public:
  explicit ChunkedLines(const std::string& path) : path_(path), in_(path, std::ios::binary) {
    if (!in_) throw InputError(path + ": cannot read");
    buf_.resize(kChunk);
  }

  bool next(std::string_view* line) {
    for (;;) {
      if (begin_ < end_) {
        const char* s = buf_.data() + begin_;
        if (const void* nl = std::memchr(s, '\n', end_ - begin_)) {
          const std::size_t len = static_cast<std::size_t>(static_cast<const char*>(nl) - s);
          *line = std::string_view(s, len);
          begin_ += len + 1;
          return true;
        }
      }
      if (eof_) {
        if (begin_ == end_) return false;
        *line = std::string_view(buf_.data() + begin_, end_ - begin_);
        begin_ = end_;
        return true;
      }
      // The partial line to the front, then more of the file behind it.
      const std::size_t rest = end_ - begin_;
      if (begin_ > 0 && rest > 0) std::memmove(buf_.data(), buf_.data() + begin_, rest);
      begin_ = 0;
      end_ = rest;
      if (end_ == buf_.size()) buf_.resize(2 * buf_.size());
      in_.read(buf_.data() + end_, static_cast<std::streamsize>(buf_.size() - end_));
      const std::streamsize got = in_.gcount();
      if (in_.bad()) throw InputError(path_ + ": cannot read");
      end_ += static_cast<std::size_t>(got);
      eof_ = in_.eof() || got == 0;
    }
  }

 private:
  static constexpr std::size_t kChunk = std::size_t{1} << 18;
  const std::string& path_;
  std::ifstream in_;
  std::vector<char> buf_;
  std::size_t begin_ = 0, end_ = 0;
  bool eof_ = false;
};

// A cell as a number, as strtod would read it (the former reader's contract): from_chars for
// the common case, strtod on a copy for what from_chars reads differently (a leading '+', hex,
// out-of-range values, anything it does not consume whole), so the accepted set and the values
// are unchanged.
bool parseCell(std::string_view text, double* out) {
  if (text.empty()) return false;
  const char* b = text.data();
  const char* e = b + text.size();
  if (*b != '+') {
    const auto r = std::from_chars(b, e, *out);
    if (r.ec == std::errc() && r.ptr == e) return std::isfinite(*out);
  }
  char buf[128];
  std::string longText;
  const char* c = nullptr;
  if (text.size() < sizeof buf) {
    std::memcpy(buf, b, text.size());
    buf[text.size()] = '\0';
    c = buf;
  } else {
    longText.assign(text);
    c = longText.c_str();
  }
  errno = 0;
  char* end = nullptr;
  *out = std::strtod(c, &end);
  return end == c + text.size() && errno != ERANGE && std::isfinite(*out);
}

}  // namespace

StepData readStepCsv(const std::string& path, const std::string& timeColumn,
                     const std::string& inputColumn, const std::string& outputColumn) {
  // Views into a chunk of the file: no std::string per line or per cell (the former
  // getline-and-split reader spent most of an `ident` on its allocations).
  ChunkedLines lines(path);
  StepData data;
  data.source = path;
  int lineNo = 0;
  auto nextLine = [&](std::string_view* line) {
    if (!lines.next(line)) return false;
    ++lineNo;
    return true;
  };
  std::string_view line;
  std::vector<std::string> header;
  while (nextLine(&line)) {
    const std::string_view tl = trimView(line);
    if (tl.empty() || tl[0] == '#') continue;
    header = splitCsv(std::string(line));
    break;
  }
  if (header.empty()) throw InputError(path + ": empty file (expected a header row)");
  auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) {
      std::string list;
      for (const auto& h : header) list += (list.empty() ? "" : ", ") + h;
      throw InputError(path + ":" + std::to_string(lineNo) + ": no column '" + name +
                       "' (columns: " + list + ")");
    }
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t ct = column(timeColumn), cu = column(inputColumn), cy = column(outputColumn);
  const std::size_t needed = std::max({ct, cu, cy}) + 1;
  // A rough row count from the file size keeps the three vectors from reallocating many times.
  std::error_code sizeError;
  const std::uintmax_t fileSize = std::filesystem::file_size(path, sizeError);
  const std::size_t size = sizeError ? 0 : static_cast<std::size_t>(fileSize);
  const std::size_t guess = std::min<std::size_t>(size / (2 * needed + 1), std::size_t{1} << 26);
  data.t.reserve(guess);
  data.u.reserve(guess);
  data.y.reserve(guess);
  std::string_view cells[3];  // the time, input and output cells of the current row
  const std::size_t wanted[3] = {ct, cu, cy};
  const std::string* names[3] = {&timeColumn, &inputColumn, &outputColumn};
  std::vector<double>* columns[3] = {&data.t, &data.u, &data.y};
  while (nextLine(&line)) {
    const std::string_view tl = trimView(line);
    if (tl.empty() || tl[0] == '#') continue;
    // Cells are split on every ',' (a trailing ',' ends with an empty cell), as before.
    std::size_t cell = 0, begin = 0;
    for (std::size_t k = 0; k <= line.size() && cell < needed; ++k) {
      if (k == line.size() || line[k] == ',') {
        for (int w = 0; w < 3; ++w) {
          if (wanted[w] == cell) cells[w] = trimView(line.substr(begin, k - begin));
        }
        ++cell;
        begin = k + 1;
      }
    }
    if (cell < needed) {
      const std::size_t count =
          static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')) + 1;
      throw InputError(path + ":" + std::to_string(lineNo) + ": " + std::to_string(count) +
                       " cells, column '" + header[needed - 1] + "' is missing");
    }
    for (int w = 0; w < 3; ++w) {
      double v = 0.0;
      if (!parseCell(cells[w], &v))
        throw InputError(path + ":" + std::to_string(lineNo) + ": column '" + *names[w] + "': '" +
                         std::string(cells[w]) + "' is not a number");
      columns[w]->push_back(v);
    }
    if (data.t.size() > 1 && !(data.t.back() > data.t[data.t.size() - 2]))
      throw InputError(path + ":" + std::to_string(lineNo) + ": column '" + timeColumn +
                       "': " + std::string(cells[0]) + " is not after the previous time");
  }
  // Every sample was checked as it was read (finite cells, time increasing, equal lengths by
  // construction): only the sample count is left of validate(), which locateStep() and the fits
  // run again anyway.
  if (data.size() < 8) data.validate();
  return data;
}

}  // namespace cmg::core
