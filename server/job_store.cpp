#include "job_store.hpp"

#include <sqlite3.h>

#include <chrono>
#include <cstring>
#include <sstream>

namespace craterd {

using crater::HistoryRow;
using crater::kHistoryCount;
using crater::v1::JobState;

std::int64_t now_us() {
  using namespace std::chrono;
  return duration_cast<microseconds>(system_clock::now().time_since_epoch()).count();
}

namespace {

constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS jobs (
  seq           INTEGER PRIMARY KEY AUTOINCREMENT,
  id            TEXT    NOT NULL UNIQUE,
  name          TEXT    NOT NULL,
  state         INTEGER NOT NULL,
  spec          BLOB    NOT NULL,
  create_us     INTEGER NOT NULL,
  start_us      INTEGER NOT NULL DEFAULT 0,
  end_us        INTEGER NOT NULL DEFAULT 0,
  attempts      INTEGER NOT NULL DEFAULT 0,
  message       TEXT    NOT NULL DEFAULT '',
  end_reason    TEXT    NOT NULL DEFAULT '',
  result_size   INTEGER NOT NULL DEFAULT 0,
  result_sha256 TEXT    NOT NULL DEFAULT '',
  sample_count  INTEGER NOT NULL DEFAULT 0,
  last_sample   BLOB,
  resumed_from  REAL
);
CREATE INDEX IF NOT EXISTS jobs_by_state ON jobs(state, seq);
CREATE TABLE IF NOT EXISTS job_labels (
  seq   INTEGER NOT NULL REFERENCES jobs(seq) ON DELETE CASCADE,
  key   TEXT    NOT NULL,
  value TEXT    NOT NULL,
  PRIMARY KEY (seq, key)
);
CREATE INDEX IF NOT EXISTS job_labels_by_pair ON job_labels(key, value);
CREATE TABLE IF NOT EXISTS job_history (
  seq     INTEGER PRIMARY KEY REFERENCES jobs(seq) ON DELETE CASCADE,
  columns TEXT NOT NULL,
  rows    BLOB NOT NULL
);
)sql";

constexpr const char* kJobColumns =
    "seq, id, name, state, spec, create_us, start_us, end_us, attempts, message, end_reason, "
    "result_size, result_sha256, sample_count, last_sample, resumed_from";

std::string history_columns() {
  std::string columns;
  for (const auto name : crater::kHistoryNames) {
    if (!columns.empty()) columns += ',';
    columns += name;
  }
  return columns;
}

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::stringstream stream(text);
  std::string part;
  while (std::getline(stream, part, separator)) parts.push_back(part);
  return parts;
}

}  // namespace

// A prepared statement, finalized on scope exit.
class JobStore::Statement {
 public:
  Statement(sqlite3* db, const std::string& sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &statement_, nullptr) != SQLITE_OK) {
      throw StoreError(std::string("sqlite prepare: ") + sqlite3_errmsg(db));
    }
  }
  ~Statement() { sqlite3_finalize(statement_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& bind(int index, std::int64_t value) {
    check(sqlite3_bind_int64(statement_, index, value));
    return *this;
  }
  Statement& bind(int index, const std::string& value) {
    check(sqlite3_bind_text(statement_, index, value.data(), static_cast<int>(value.size()),
                            SQLITE_TRANSIENT));
    return *this;
  }
  // An empty blob is bound as one, never as NULL (a job that ended before its
  // first sample has an empty history, and the column is NOT NULL).
  Statement& bind_blob(int index, const void* data, std::size_t size) {
    check(size == 0 ? sqlite3_bind_zeroblob(statement_, index, 0)
                    : sqlite3_bind_blob64(statement_, index, data, size, SQLITE_TRANSIENT));
    return *this;
  }
  Statement& bind(int index, std::optional<double> value) {
    check(value ? sqlite3_bind_double(statement_, index, *value) : sqlite3_bind_null(statement_, index));
    return *this;
  }
  std::optional<double> real_or_null(int column) {
    if (sqlite3_column_type(statement_, column) == SQLITE_NULL) return std::nullopt;
    return sqlite3_column_double(statement_, column);
  }
  Statement& bind_null(int index) {
    check(sqlite3_bind_null(statement_, index));
    return *this;
  }
  // True while there is a row.
  bool step() {
    const int code = sqlite3_step(statement_);
    if (code == SQLITE_ROW) return true;
    if (code == SQLITE_DONE) return false;
    throw StoreError(std::string("sqlite step: ") + sqlite3_errmsg(db_));
  }
  void run() {
    while (step()) {
    }
  }
  std::int64_t integer(int column) { return sqlite3_column_int64(statement_, column); }
  std::string text(int column) {
    const auto* data = sqlite3_column_text(statement_, column);
    return data ? std::string(reinterpret_cast<const char*>(data),
                              static_cast<std::size_t>(sqlite3_column_bytes(statement_, column)))
                : std::string();
  }
  std::string blob(int column) {
    const auto* data = static_cast<const char*>(sqlite3_column_blob(statement_, column));
    return data ? std::string(data, static_cast<std::size_t>(sqlite3_column_bytes(statement_, column)))
                : std::string();
  }

 private:
  void check(int code) {
    if (code != SQLITE_OK) throw StoreError(std::string("sqlite bind: ") + sqlite3_errstr(code));
  }
  sqlite3* db_;
  sqlite3_stmt* statement_ = nullptr;
};

namespace {

// BEGIN IMMEDIATE ... COMMIT, rolled back if anything throws.
class Transaction {
 public:
  explicit Transaction(sqlite3* db) : db_(db) { exec("BEGIN IMMEDIATE"); }
  ~Transaction() {
    if (!committed_) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
  }
  void commit() {
    exec("COMMIT");
    committed_ = true;
  }

 private:
  void exec(const char* sql) {
    char* error = nullptr;
    if (sqlite3_exec(db_, sql, nullptr, nullptr, &error) != SQLITE_OK) {
      std::string text = error ? error : "unknown error";
      sqlite3_free(error);
      throw StoreError(std::string("sqlite ") + sql + ": " + text);
    }
  }
  sqlite3* db_;
  bool committed_ = false;
};

}  // namespace

JobStore::JobStore(const std::filesystem::path& database) {
  const int flags = SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX;
  if (sqlite3_open_v2(database.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
    std::string message = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw StoreError("cannot open " + database.string() + ": " + message);
  }
  sqlite3_busy_timeout(db_, 5000);
  execute("PRAGMA journal_mode=WAL");
  execute("PRAGMA synchronous=FULL");
  execute("PRAGMA foreign_keys=ON");
  // 256 KiB of page cache: the store reads a row or a page of rows at a time
  // and the OS caches the file; SQLite's default 2 MB only grows the
  // daemon's RSS as jobs.db grows (the soak benchmark saw +10-18% over the
  // first 1000 jobs with it, flat without).
  execute("PRAGMA cache_size=-256");
  execute(kSchema);
  add_column_if_missing("resumed_from", "REAL");
}

// A database of an earlier version lacks the columns added since: add them
// (every new column takes NULL or its default for the jobs already there).
void JobStore::add_column_if_missing(const char* column, const char* type) {
  sqlite3_stmt* probe = nullptr;
  const std::string select = std::string("SELECT ") + column + " FROM jobs LIMIT 0";
  const bool present = sqlite3_prepare_v2(db_, select.c_str(), -1, &probe, nullptr) == SQLITE_OK;
  sqlite3_finalize(probe);
  if (!present) execute((std::string("ALTER TABLE jobs ADD COLUMN ") + column + " " + type).c_str());
}

JobStore::~JobStore() { sqlite3_close(db_); }

void JobStore::execute(const char* sql) {
  char* error = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &error) != SQLITE_OK) {
    std::string text = error ? error : "unknown error";
    sqlite3_free(error);
    throw StoreError("sqlite: " + text);
  }
}

void JobStore::insert(JobRecord& record) {
  std::lock_guard lock(mutex_);
  Transaction transaction(db_);
  std::string spec;
  record.spec.SerializeToString(&spec);
  Statement insert_job(db_,
                       "INSERT INTO jobs (id, name, state, spec, create_us) VALUES (?, ?, ?, ?, ?)");
  insert_job.bind(1, record.id).bind(2, record.name).bind(3, std::int64_t{record.state});
  insert_job.bind_blob(4, spec.data(), spec.size()).bind(5, record.create_us).run();
  record.seq = sqlite3_last_insert_rowid(db_);
  for (const auto& [key, value] : record.labels) {
    Statement insert_label(db_, "INSERT INTO job_labels (seq, key, value) VALUES (?, ?, ?)");
    insert_label.bind(1, record.seq).bind(2, key).bind(3, value).run();
  }
  transaction.commit();
}

JobRecord JobStore::read_row(Statement& statement) {
  JobRecord record;
  record.seq = statement.integer(0);
  record.id = statement.text(1);
  record.name = statement.text(2);
  record.state = static_cast<JobState>(statement.integer(3));
  const std::string spec = statement.blob(4);
  if (!record.spec.ParseFromString(spec)) throw StoreError("corrupt spec of job " + record.id);
  record.create_us = statement.integer(5);
  record.start_us = statement.integer(6);
  record.end_us = statement.integer(7);
  record.attempts = static_cast<std::uint32_t>(statement.integer(8));
  record.message = statement.text(9);
  record.end_reason = statement.text(10);
  record.result_size = static_cast<std::uint64_t>(statement.integer(11));
  record.result_sha256 = statement.text(12);
  record.sample_count = static_cast<std::uint64_t>(statement.integer(13));
  const std::string last = statement.blob(14);
  if (last.size() == sizeof(HistoryRow)) {
    HistoryRow row;
    std::memcpy(row.data(), last.data(), sizeof(HistoryRow));
    record.last_sample = row;
  }
  record.resumed_from = statement.real_or_null(15);
  return record;
}

void JobStore::load_labels(JobRecord& record) {
  Statement labels(db_, "SELECT key, value FROM job_labels WHERE seq = ?");
  labels.bind(1, record.seq);
  while (labels.step()) record.labels[labels.text(0)] = labels.text(1);
}

std::optional<JobRecord> JobStore::get(const std::string& id) {
  std::lock_guard lock(mutex_);
  Statement select(db_, std::string("SELECT ") + kJobColumns + " FROM jobs WHERE id = ?");
  select.bind(1, id);
  if (!select.step()) return std::nullopt;
  JobRecord record = read_row(select);
  load_labels(record);
  return record;
}

std::vector<JobRecord> JobStore::list(const JobFilter& filter) {
  std::lock_guard lock(mutex_);
  std::string sql = std::string("SELECT ") + kJobColumns + " FROM jobs WHERE seq > ?";
  if (filter.state != crater::v1::JOB_STATE_UNSPECIFIED) sql += " AND state = ?";
  for (std::size_t i = 0; i < filter.labels.size(); ++i) {
    sql += " AND seq IN (SELECT seq FROM job_labels WHERE key = ? AND value = ?)";
  }
  sql += " ORDER BY seq LIMIT ?";
  Statement select(db_, sql);
  int index = 1;
  select.bind(index++, filter.after_seq);
  if (filter.state != crater::v1::JOB_STATE_UNSPECIFIED) {
    select.bind(index++, std::int64_t{filter.state});
  }
  for (const auto& [key, value] : filter.labels) {
    select.bind(index, key).bind(index + 1, value);
    index += 2;
  }
  select.bind(index++, std::int64_t{filter.limit});
  std::vector<JobRecord> records;
  while (select.step()) records.push_back(read_row(select));
  for (auto& record : records) load_labels(record);
  return records;
}

void JobStore::transition(const std::string& id, JobState from, JobState to,
                          const std::string& message) {
  Statement update(db_, "UPDATE jobs SET state = ?, message = ? WHERE id = ? AND state = ?");
  update.bind(1, std::int64_t{to}).bind(2, message).bind(3, id).bind(4, std::int64_t{from}).run();
  if (sqlite3_changes(db_) != 1) {
    throw StoreError("job " + id + " is not " + crater::v1::JobState_Name(from));
  }
}

std::uint32_t JobStore::mark_running(const std::string& id, std::int64_t start_us,
                                     std::optional<double> resumed_from) {
  std::lock_guard lock(mutex_);
  Transaction transaction(db_);
  transition(id, crater::v1::QUEUED, crater::v1::RUNNING, "");
  Statement update(db_,
                   "UPDATE jobs SET start_us = ?, attempts = attempts + 1, sample_count = 0, "
                   "last_sample = NULL, resumed_from = ? WHERE id = ?");
  update.bind(1, start_us).bind(2, resumed_from).bind(3, id).run();
  Statement select(db_, "SELECT attempts FROM jobs WHERE id = ?");
  select.bind(1, id);
  select.step();
  const auto attempts = static_cast<std::uint32_t>(select.integer(0));
  transaction.commit();
  return attempts;
}

void JobStore::mark_finished(const std::string& id, const JobOutcome& outcome) {
  std::lock_guard lock(mutex_);
  Transaction transaction(db_);
  transition(id, crater::v1::RUNNING, outcome.state, outcome.message);
  Statement update(db_,
                   "UPDATE jobs SET end_us = ?, end_reason = ?, result_size = ?, result_sha256 = ?, "
                   "sample_count = ?, last_sample = ? WHERE id = ?");
  update.bind(1, now_us()).bind(2, outcome.end_reason);
  update.bind(3, static_cast<std::int64_t>(outcome.result_size)).bind(4, outcome.result_sha256);
  update.bind(5, static_cast<std::int64_t>(outcome.history.size()));
  if (outcome.history.empty()) {
    update.bind_null(6);
  } else {
    update.bind_blob(6, outcome.history.back().data(), sizeof(HistoryRow));
  }
  update.bind(7, id).run();
  Statement history(db_,
                    "INSERT OR REPLACE INTO job_history (seq, columns, rows) "
                    "SELECT seq, ?, ? FROM jobs WHERE id = ?");
  history.bind(1, history_columns());
  history.bind_blob(2, outcome.history.data(), outcome.history.size() * sizeof(HistoryRow));
  history.bind(3, id).run();
  transaction.commit();
}

void JobStore::mark_cancelled_queued(const std::string& id, const std::string& message) {
  std::lock_guard lock(mutex_);
  Transaction transaction(db_);
  transition(id, crater::v1::QUEUED, crater::v1::CANCELLED, message);
  Statement update(db_, "UPDATE jobs SET end_us = ?, end_reason = 'cancelled' WHERE id = ?");
  update.bind(1, now_us()).bind(2, id).run();
  transaction.commit();
}

void JobStore::mark_requeued(const std::string& id, const std::string& message) {
  std::lock_guard lock(mutex_);
  Transaction transaction(db_);
  transition(id, crater::v1::RUNNING, crater::v1::QUEUED, message);
  transaction.commit();
}

std::vector<std::string> JobStore::requeue_running() {
  std::lock_guard lock(mutex_);
  Transaction transaction(db_);
  std::vector<std::string> ids;
  {
    Statement select(db_, "SELECT id FROM jobs WHERE state = ? ORDER BY seq");
    select.bind(1, std::int64_t{crater::v1::RUNNING});
    while (select.step()) ids.push_back(select.text(0));
  }
  Statement update(db_,
                   "UPDATE jobs SET state = ?, message = 'the daemon stopped while it ran; "
                   "queued again' WHERE state = ?");
  update.bind(1, std::int64_t{crater::v1::QUEUED}).bind(2, std::int64_t{crater::v1::RUNNING}).run();
  transaction.commit();
  return ids;
}

std::vector<JobRecord> JobStore::queued() {
  JobFilter filter;
  filter.state = crater::v1::QUEUED;
  filter.limit = -1;  // SQLite: no limit
  return list(filter);
}

std::vector<HistoryRow> JobStore::history(const std::string& id) {
  std::lock_guard lock(mutex_);
  Statement select(db_,
                   "SELECT h.columns, h.rows FROM job_history h JOIN jobs j ON j.seq = h.seq "
                   "WHERE j.id = ?");
  select.bind(1, id);
  std::vector<HistoryRow> rows;
  if (!select.step()) return rows;
  // Columns are matched by name: a file written by another version of the
  // daemon keeps its meaning.
  const auto columns = split(select.text(0), ',');
  const std::string data = select.blob(1);
  if (columns.empty() || data.size() % (columns.size() * sizeof(double)) != 0) {
    throw StoreError("corrupt history of job " + id);
  }
  std::vector<std::size_t> target(columns.size());
  for (std::size_t c = 0; c < columns.size(); ++c) target[c] = crater::history_index(columns[c]);
  const std::size_t count = data.size() / (columns.size() * sizeof(double));
  rows.resize(count);
  for (std::size_t r = 0; r < count; ++r) {
    rows[r].fill(0.0);
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (target[c] >= kHistoryCount) continue;
      std::memcpy(&rows[r][target[c]], data.data() + (r * columns.size() + c) * sizeof(double),
                  sizeof(double));
    }
  }
  return rows;
}

}  // namespace craterd
