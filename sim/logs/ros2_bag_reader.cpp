// SPDX-License-Identifier: Apache-2.0
// ROS 2 bags stored as SQLite (rosbag2's sqlite3 storage): the topics table
// names each topic's type and serialization, the messages table holds each
// message's receive time (ns) and its CDR bytes, which Fast CDR decodes
// field by field in the layout of the ROS 2 message definitions. A bag
// folder's metadata.yaml lists its .db3 files, read in order.
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>

#include <fastcdr/exceptions/Exception.h>
#include <sqlite3.h>

#include "sim/config/config_error.h"
#include "sim/config/yaml_reader.h"
#include "sim/logs/bag_reader.h"
#include "sim/logs/bag_message_decode.h"
#include "sim/logs/read_progress.h"
#include "sim/logs/serialized_messages.h"
#include "sim/logs/rosbag2_compression.h"

namespace driftlab {

namespace {

namespace fs = std::filesystem;

class Database {
 public:
  explicit Database(const std::string& path) {
    if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
      const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
      sqlite3_close(db_);
      throw ConfigError({path, 0, 0}, "does not open as SQLite: " + why);
    }
  }
  ~Database() { sqlite3_close(db_); }
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;
  sqlite3* get() const { return db_; }

 private:
  sqlite3* db_ = nullptr;
};

class Statement {
 public:
  Statement(const Database& db, const char* sql, const std::string& path) {
    if (sqlite3_prepare_v2(db.get(), sql, -1, &statement_, nullptr) != SQLITE_OK) {
      throw ConfigError({path, 0, 0}, std::string("is not a rosbag2 SQLite file: ") + sqlite3_errmsg(db.get()));
    }
  }
  ~Statement() { sqlite3_finalize(statement_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  sqlite3_stmt* get() const { return statement_; }
  bool step(const std::string& path) {
    const int rc = sqlite3_step(statement_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw ConfigError({path, 0, 0}, std::string("cannot be read: ") + sqlite3_errstr(rc));
  }
  std::string text(int column) const {
    const unsigned char* t = sqlite3_column_text(statement_, column);
    return t ? reinterpret_cast<const char*>(t) : "";
  }

 private:
  sqlite3_stmt* statement_ = nullptr;
};

struct Ros2Topic {
  std::int64_t id = 0;
  std::string file;  // the database opened (a decompressed copy of a FILE-compressed bag's)
  std::string name;  // the bag's own file, for messages
};

class Ros2BagReader : public BagReader {
 public:
  explicit Ros2BagReader(const std::string& path) : BagReader(path) {
    std::error_code error;
    if (fs::is_directory(path, error)) {
      const Rosbag2Metadata metadata = read_rosbag2_metadata(path);
      if (metadata.storage != "sqlite3") throw ConfigError({path, 0, 0}, "is a rosbag2 folder of " + metadata.storage + " storage, not sqlite3");
      files_ = metadata.files;
      zstd_messages_ = metadata.zstd_messages;
      counts_ = metadata.message_counts;
      if (metadata.zstd_files) {
        for (const std::string& file : files_) check_input_file(file);
        decompressed_ = std::make_unique<DecompressedBagFiles>(metadata.files);
        names_ = files_;  // messages name the files of the bag, not their copies
        files_ = decompressed_->paths();
      }
    } else {
      files_ = {path};
    }
    if (names_.empty()) names_ = files_;
    std::map<std::string, BagTopic> topics;
    for (std::size_t f = 0; f < files_.size(); ++f) {
      const std::string& file = files_[f];
      check_input_file(file);
      Database db(file);
      Statement list(db, "SELECT id, name, type, serialization_format FROM topics", file);
      while (list.step(file)) {
        const std::string name = list.text(1);
        const std::string type = ros1_type_name(list.text(2));
        const std::string format = list.text(3);
        if (format != "cdr") throw ConfigError({names_[f], 0, 0}, "topic " + name + " is serialized as '" + format + "', not CDR");
        BagTopic& topic = topics[name];
        if (!topic.type.empty() && topic.type != type) {
          throw ConfigError({names_[f], 0, 0}, "topic " + name + " holds both " + topic.type + " and " + type + " messages");
        }
        topic.name = name;
        topic.type = type;
        ids_[name].push_back({sqlite3_column_int64(list.get(), 0), file, names_[f]});
      }
    }
    // metadata.yaml's counts spare a scan of every file (a third of a
    // replay's time); for_each holds the files to them.
    bool counted = !counts_.empty();
    for (const auto& [name, topic] : topics) counted = counted && counts_.count(name) > 0;
    for (std::size_t f = 0; f < files_.size() && !counted; ++f) {
      const std::string& file = files_[f];
      Database db(file);
      Statement counts(db, "SELECT topic_id, COUNT(*) FROM messages GROUP BY topic_id", file);
      while (counts.step(file)) {
        for (auto& [name, entries] : ids_) {
          for (const Ros2Topic& entry : entries) {
            if (entry.file == file && entry.id == sqlite3_column_int64(counts.get(), 0)) {
              topics[name].messages += static_cast<std::size_t>(sqlite3_column_int64(counts.get(), 1));
            }
          }
        }
      }
    }
    for (auto& [name, topic] : topics) {
      if (counted) topic.messages = counts_.at(name);
      topics_.push_back(topic);
    }
    if (!counted) counts_.clear();
  }

  void for_each(const std::string& topic_name, const BagMessageVisitor& visit) override {
    const BagTopic* topic = readable_topic(topic_name);
    std::vector<BagMessage> decoded;
    std::size_t earlier_files = 0;  // messages of the topic in the bag's earlier files
    ReadProgressReporter progress(path_ + ", topic " + topic_name, 2 * topic->messages);  // gathered, then decoded
    for (const Ros2Topic& entry : ids_.at(topic_name)) {
      Database db(entry.file);
      // In the table's order, then sorted by time here: ORDER BY timestamp
      // walks rosbag2's timestamp index and fetches each row apart, 45% slower.
      Statement select(db, "SELECT timestamp, data FROM messages WHERE topic_id = ? ORDER BY id", entry.file);
      sqlite3_bind_int64(select.get(), 1, entry.id);
      SerializedMessages serialized;
      while (select.step(entry.file)) {
        const void* data = sqlite3_column_blob(select.get(), 1);
        const auto size = static_cast<std::size_t>(sqlite3_column_bytes(select.get(), 1));
        if (!counts_.empty() && earlier_files + serialized.size() == topic->messages) {
          throw ConfigError({(fs::path(path_) / "metadata.yaml").string(), 0, 0},
                            "topic " + topic_name + ": the bag holds more messages than its message_count, " + std::to_string(topic->messages));
        }
        if (size > kMostBagMessageBytes) {
          throw ConfigError({entry.name, 0, 0}, "topic " + topic_name + ", message " + std::to_string(earlier_files + serialized.size() + 1) +
                                                    " (in the file's order): over 64 MB");
        }
        serialized.add(sqlite3_column_int64(select.get(), 0), MessageEncoding::kCdr, data, size);
        progress.at(2 * earlier_files + serialized.size());
      }
      serialized.for_each_in_time_order([&](std::size_t index, std::int64_t receive_ns, MessageEncoding encoding, const std::uint8_t* data,
                                            std::size_t size) {
        progress.at(2 * earlier_files + serialized.size() + index);
        // Named only for an error: a long topic's messages build no strings.
        const auto where = [&] { return "topic " + topic_name + ", message " + std::to_string(earlier_files + index) + ": "; };
        std::vector<std::uint8_t> decompressed;
        decoded.clear();
        try {
          if (zstd_messages_) {
            decompressed = zstd_message(data, size);
            data = decompressed.data(), size = decompressed.size();
          }
          decode_bag_message(encoding, topic->type, receive_ns, data, size, &decoded);
        } catch (const ConfigError& e) {
          throw ConfigError({entry.name, 0, 0}, where() + "does not decode: " + e.message());
        } catch (const eprosima::fastcdr::exception::Exception& e) {
          throw ConfigError({entry.name, 0, 0}, where() + "does not decode as " + topic->type + ": " + e.what());
        } catch (const std::runtime_error& e) {
          throw ConfigError({entry.name, 0, 0}, where() + e.what());
        }
        for (BagMessage& m : decoded) visit(m);
      });
      earlier_files += serialized.size();
    }
  }

 private:
  std::unique_ptr<DecompressedBagFiles> decompressed_;  // FILE-compressed: the copies read, removed with the reader
  bool zstd_messages_ = false;
  std::vector<std::string> files_, names_;
  std::map<std::string, std::vector<Ros2Topic>> ids_;
  std::map<std::string, std::size_t> counts_;  // metadata.yaml's, when it gives every topic's
};

}  // namespace

std::unique_ptr<BagReader> open_ros2_bag(const std::string& path) { return std::make_unique<Ros2BagReader>(path); }

}  // namespace driftlab
