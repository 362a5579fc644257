#include "campaign_record.hpp"

#include <google/protobuf/util/json_util.h>
#include <google/protobuf/util/message_differencer.h>

#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "io/durable_file.hpp"
#include "io/result_summary.hpp"

namespace crater::cli {

namespace {

std::string csv_cell(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) out += (c == '"') ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string number_text(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

bool same_points(const v1::CampaignRecord& record, const Study& study) {
  if (record.points_size() != static_cast<int>(study.points.size())) return false;
  for (int i = 0; i < record.points_size(); ++i) {
    const StudyPoint& point = study.points[static_cast<std::size_t>(i)];
    if (record.points(i).name() != point.name) return false;
    if (!google::protobuf::util::MessageDifferencer::Equivalent(record.points(i).params(), point.params))
      return false;
  }
  return true;
}

}  // namespace

std::filesystem::path record_path(const std::filesystem::path& dir) { return dir / "campaign.json"; }

std::filesystem::path result_path(const std::filesystem::path& dir, const std::string& point) {
  return dir / "results" / (point + ".h5");
}

const char* point_state_text(v1::PointState state) {
  switch (state) {
    case v1::POINT_SUBMITTED: return "SUBMITTED";
    case v1::POINT_SUCCEEDED: return "SUCCEEDED";
    case v1::POINT_FAILED: return "FAILED";
    default: return "PENDING";
  }
}

bool point_done(const v1::CampaignPoint& point) {
  return point.state() == v1::POINT_SUCCEEDED || point.state() == v1::POINT_FAILED;
}

v1::CampaignRecord read_record(const std::filesystem::path& dir) {
  const std::filesystem::path path = record_path(dir);
  std::ifstream file(path);
  if (!file) throw std::runtime_error("no campaign in " + dir.string() + " (" + path.string() + " is missing)");
  std::stringstream text;
  text << file.rdbuf();
  v1::CampaignRecord record;
  const auto status = google::protobuf::util::JsonStringToMessage(text.str(), &record);
  if (!status.ok()) throw std::runtime_error(path.string() + " is damaged: " + std::string(status.message()));
  return record;
}

v1::CampaignRecord open_record(const std::filesystem::path& dir, const Study& study, const std::string& backend) {
  if (std::filesystem::exists(record_path(dir))) {
    v1::CampaignRecord record = read_record(dir);
    if (record.name() != study.name || !same_points(record, study))
      throw std::runtime_error(dir.string() + " holds another study ('" + record.name() + "', " +
                               std::to_string(record.points_size()) +
                               " points); give a new --out to start this one");
    return record;
  }
  v1::CampaignRecord record;
  record.set_name(study.name);
  *record.mutable_study() = study.source;
  record.set_backend(backend);
  for (const StudyPoint& point : study.points) {
    v1::CampaignPoint* entry = record.add_points();
    entry->set_name(point.name);
    *entry->mutable_params() = point.params;
    entry->set_state(v1::POINT_PENDING);
  }
  return record;
}

void save_record(const std::filesystem::path& dir, const v1::CampaignRecord& record) {
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = true;
  options.always_print_primitive_fields = true;
  std::string text;
  (void)google::protobuf::util::MessageToJsonString(record, &text, options);
  const std::filesystem::path path = record_path(dir);
  const std::filesystem::path temporary = path.string() + ".tmp";
  {
    std::ofstream file(temporary, std::ios::trunc);
    file << text;
    if (!file.flush()) throw std::runtime_error("cannot write " + temporary.string());
  }
  durable_rename(temporary, path);
}

void write_results_csv(const std::filesystem::path& dir, const v1::CampaignRecord& record) {
  std::set<std::string> params, numbers, texts;
  std::vector<SummaryFigures> figures(static_cast<std::size_t>(record.points_size()));
  for (int i = 0; i < record.points_size(); ++i) {
    const v1::CampaignPoint& point = record.points(i);
    for (const auto& [path, value] : point.params().fields()) params.insert(path);
    if (point.state() != v1::POINT_SUCCEEDED) continue;
    try {
      figures[static_cast<std::size_t>(i)] = read_result_summary((dir / point.result()).string());
    } catch (const std::exception&) {
      continue;  // a result removed by hand: its row keeps its parameters
    }
    for (const auto& entry : figures[static_cast<std::size_t>(i)].numbers) numbers.insert(entry.first);
    for (const auto& entry : figures[static_cast<std::size_t>(i)].texts) texts.insert(entry.first);
  }
  std::ostringstream out;
  out << "point,state";
  for (const auto& name : params) out << ',' << csv_cell(name);
  for (const auto& name : numbers) out << ',' << csv_cell(name);
  for (const auto& name : texts) out << ',' << csv_cell(name);
  out << ",message\n";
  for (int i = 0; i < record.points_size(); ++i) {
    const v1::CampaignPoint& point = record.points(i);
    const SummaryFigures& f = figures[static_cast<std::size_t>(i)];
    out << point.name() << ',' << point_state_text(point.state());
    for (const auto& name : params) {
      const auto& fields = point.params().fields();
      out << ',' << (fields.count(name) ? csv_cell(value_text(fields.at(name))) : "");
    }
    for (const auto& name : numbers) out << ',' << (f.numbers.count(name) ? number_text(f.numbers.at(name)) : "");
    for (const auto& name : texts) out << ',' << (f.texts.count(name) ? csv_cell(f.texts.at(name)) : "");
    out << ',' << csv_cell(point.message()) << '\n';
  }
  const std::filesystem::path path = dir / "results.csv";
  const std::filesystem::path temporary = path.string() + ".tmp";
  {
    std::ofstream file(temporary, std::ios::trunc);
    file << out.str();
    if (!file.flush()) throw std::runtime_error("cannot write " + temporary.string());
  }
  durable_rename(temporary, path);
}

}  // namespace crater::cli
