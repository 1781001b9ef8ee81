#include "mmeloc/recorder/recording.hpp"

#include <cstdio>
#include <regex>
#include <optional>
#include <system_error>

namespace mmeloc::recorder {

namespace fs = std::filesystem;

namespace {

/// `<stem>_<digits><ext>` as SplitWriter names the files of a split recording.
struct Numbered {
  std::string stem;
  std::string ext;
  int index = 0;
};

std::optional<Numbered> parse_numbered(const fs::path& file) {
  static const std::regex pattern(R"(^(.+)_([0-9]{4,9})(\.[^.]+)?$)");
  const std::string name = file.filename().string();
  std::smatch m;
  if (!std::regex_match(name, m, pattern)) return std::nullopt;
  return Numbered{m[1].str(), m[3].matched ? m[3].str() : "", std::stoi(m[2].str())};
}

std::string numbered_name(const std::string& stem, int index, const std::string& ext) {
  char digits[16];
  std::snprintf(digits, sizeof digits, "_%04d", index);
  return stem + digits + ext;
}

/// Numbered files of every set in `dir`: (stem, ext) -> index -> path.
std::map<std::pair<std::string, std::string>, std::map<int, fs::path>> numbered_sets(
    const fs::path& dir) {
  std::map<std::pair<std::string, std::string>, std::map<int, fs::path>> sets;
  std::error_code ec;
  for (fs::directory_iterator it(dir.empty() ? fs::path(".") : dir, ec), end; !ec && it != end;
       it.increment(ec)) {
    if (!it->is_regular_file(ec)) continue;
    if (auto n = parse_numbered(it->path())) {
      sets[{n->stem, n->ext}][n->index] = it->path();
    }
  }
  return sets;
}

RecordingFiles from_set(const fs::path& dir, const std::string& stem, const std::string& ext,
                        const std::map<int, fs::path>& set, int from_index) {
  RecordingFiles r;
  r.split = true;
  int last = -1;
  for (const auto& [index, path] : set) {
    if (index < from_index) continue;
    if (r.files.empty()) {
      r.first_index = index;
    } else {
      for (int gap = last + 1; gap < index; ++gap) {
        r.missing_files.push_back(dir / numbered_name(stem, gap, ext));
      }
    }
    r.files.push_back(path);
    last = index;
  }
  return r;
}

}  // namespace

RecordingFiles find_recording_files(const fs::path& given) {
  std::error_code ec;
  const std::string name = given.string();
  if (fs::is_directory(given, ec)) {
    const auto sets = numbered_sets(given);
    if (sets.empty()) {
      throw BagFormatError(name + ": directory holds no split recording (files named "
                           "<stem>_NNNN<ext>); give a recording file");
    }
    if (sets.size() > 1) {
      std::string list;
      for (const auto& [key, files] : sets) {
        list += (list.empty() ? "" : ", ") + numbered_name(key.first, files.begin()->first,
                                                           key.second);
      }
      throw BagFormatError(name + ": directory holds several split recordings (" + list +
                           "); give the first file of one");
    }
    const auto& [key, files] = *sets.begin();
    return from_set(given, key.first, key.second, files, 0);
  }
  if (fs::exists(given, ec)) {
    if (auto n = parse_numbered(given)) {
      const auto sets = numbered_sets(given.parent_path());
      auto it = sets.find({n->stem, n->ext});
      if (it != sets.end()) {
        return from_set(given.parent_path(), n->stem, n->ext, it->second, n->index);
      }
    }
    RecordingFiles r;
    r.files.push_back(given);  // one file (BagReader says what is wrong with it, if anything)
    return r;
  }
  // The base name of a split recording: run.db3 for run_0000.db3, run_0001.db3, ...
  const std::string stem = given.stem().string();
  const std::string ext = given.extension().string();
  const auto sets = numbered_sets(given.parent_path());
  std::vector<std::pair<std::string, const std::map<int, fs::path>*>> matching;
  for (const auto& [key, files] : sets) {
    if (key.first == stem && (ext.empty() || key.second == ext)) {
      matching.emplace_back(key.second, &files);
    }
  }
  if (matching.empty()) {
    throw BagFormatError(name + ": no such recording file (nor numbered files " +
                         numbered_name(stem, 0, ext.empty() ? ".<ext>" : ext) +
                         ", ... of a split recording)");
  }
  if (matching.size() > 1) {
    throw BagFormatError(name + ": several split recordings have this stem (extensions " +
                         matching[0].first + ", " + matching[1].first + "); give the extension");
  }
  return from_set(given.parent_path(), stem, matching[0].first, *matching[0].second, 0);
}

Recording::Recording(const fs::path& given, bool check) : files_(find_recording_files(given)) {
  std::map<std::pair<std::string, std::string>, std::size_t> by_key;
  for (const auto& file : files_.files) {
    bags_.push_back(std::make_unique<BagReader>(file, check));
    auto& index = topic_index_.emplace_back();
    for (const auto& t : bags_.back()->topics()) {
      auto [it, inserted] = by_key.try_emplace({t.name, t.pad}, topics_.size());
      if (inserted) {
        TopicRecord merged = t;
        merged.id = static_cast<std::int64_t>(topics_.size() + 1);
        merged.message_count = 0;
        merged.bytes = 0;
        merged.missing = 0;
        merged.first_receive_ns = merged.last_receive_ns = 0;
        topics_.push_back(std::move(merged));
      }
      TopicRecord& m = topics_[it->second];
      if (m.type_name != t.type_name) {
        throw BagFormatError(file.string() + ": topic " + t.name + " (pad " + t.pad +
                             ") has type " + t.type_name + " here but " + m.type_name +
                             " in an earlier file of the recording");
      }
      if (t.message_count > 0) {
        if (m.message_count == 0 || t.first_receive_ns < m.first_receive_ns) {
          m.first_receive_ns = t.first_receive_ns;
        }
        if (m.message_count == 0 || t.last_receive_ns > m.last_receive_ns) {
          m.last_receive_ns = t.last_receive_ns;
        }
      }
      m.message_count += t.message_count;
      m.bytes += t.bytes;
      m.missing += t.missing;
      index[t.id] = it->second;
    }
  }
}

Recording::~Recording() = default;

std::map<std::string, std::string> Recording::meta() const { return bags_.front()->meta(); }

std::vector<GapRecord> Recording::gaps() const {
  std::vector<GapRecord> out;
  for (std::size_t f = 0; f < bags_.size(); ++f) {
    for (GapRecord g : bags_[f]->gaps()) {
      auto it = topic_index_[f].find(g.topic_id);
      if (it == topic_index_[f].end()) continue;
      g.topic_id = topics_[it->second].id;
      out.push_back(std::move(g));
    }
  }
  return out;
}

void Recording::for_each(
    const ReadFilter& filter,
    const std::function<bool(const TopicRecord&, const MessageOut&)>& fn) const {
  bool go_on = true;
  for (std::size_t f = 0; f < bags_.size() && go_on; ++f) {
    const auto& index = topic_index_[f];
    bags_[f]->for_each(filter, [&](const TopicRecord& t, const MessageOut& m) {
      const TopicRecord& merged = topics_[index.at(t.id)];
      MessageOut out = m;
      out.topic_id = merged.id;
      go_on = fn(merged, out);
      return go_on;
    });
  }
}

std::string Recording::integrity_check() const {
  std::string report;
  for (const auto& bag : bags_) {
    const std::string r = bag->integrity_check();
    if (r != "ok") report += (report.empty() ? "" : "; ") + bag->path().string() + ": " + r;
  }
  return report.empty() ? "ok" : report;
}

std::string Recording::describe() const {
  std::string s;
  if (!files_.split) {
    s = "file:      " + files_.files.front().string() + "\n";
    return s;
  }
  char head[128];
  std::snprintf(head, sizeof head, "recording: split, %zu file(s) read from number %04d%s\n",
                files_.files.size(), files_.first_index,
                files_.missing_files.empty() ? "" : ", WITH GAPS IN THE SET");
  s = head;
  for (const auto& f : files_.files) s += "file:      " + f.string() + "\n";
  for (const auto& f : files_.missing_files) {
    s += "missing:   " + f.string() + " (gap in the numbered set: not found, not read)\n";
  }
  return s;
}

}  // namespace mmeloc::recorder
