#include "lieslam/imu/asl_folder.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sys/stat.h>

#include "lieslam/io/csv.h"
#include "lieslam/io/input_error.h"

namespace lieslam::imu {
namespace {

bool IsFile(const std::string& path) {
  struct stat info;
  return ::stat(path.c_str(), &info) == 0 && S_ISREG(info.st_mode);
}

bool IsDirectory(const std::string& path) {
  struct stat info;
  return ::stat(path.c_str(), &info) == 0 && S_ISDIR(info.st_mode);
}

// One value of the YAML subset Kalibr's sensor files use: `key: scalar`, or
// `key:` followed by indented `sub: scalar` / `sub: [a, b, ...]` lines (a
// list may continue over lines until its `]`); comments from '#'. Nested keys
// are stored as "key.sub".
struct YamlValue {
  std::string text;
  int line = 0;
};

std::map<std::string, YamlValue> ParseYamlSubset(std::istream& in,
                                                 const std::string& name) {
  std::map<std::string, YamlValue> values;
  std::string line;
  int number = 0;
  std::string parent;
  std::string open_list;  // key of a list still open
  while (std::getline(in, line)) {
    ++number;
    if (line.size() > 4096) {
      throw InputError(name, number, "line longer than 4096 bytes");
    }
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line = line.substr(0, hash);
    if (TrimmedField(line).empty()) continue;
    if (!open_list.empty()) {
      values[open_list].text += " " + TrimmedField(line);
      if (line.find(']') != std::string::npos) open_list.clear();
      continue;
    }
    const bool indented = line[0] == ' ' || line[0] == '\t';
    const size_t colon = line.find(':');
    if (colon == std::string::npos) {
      throw InputError(name, number,
                       "expected 'key: value', got '" +
                           PrintableField(TrimmedField(line)) + "'");
    }
    const std::string key_text = TrimmedField(line.substr(0, colon));
    const std::string value = TrimmedField(line.substr(colon + 1));
    if (key_text.empty()) throw InputError(name, number, "empty key");
    if (indented && parent.empty()) {
      throw InputError(name, number,
                       "indented key '" + PrintableField(key_text) +
                           "' without a parent key");
    }
    if (!indented) parent.clear();
    const std::string key = indented ? parent + "." + key_text : key_text;
    if (!indented && value.empty()) {
      parent = key_text;
      continue;
    }
    if (values.count(key) != 0) {
      throw InputError(name, number,
                       "key '" + PrintableField(key) + "' given twice");
    }
    values[key] = {value, number};
    if (!value.empty() && value[0] == '[' && value.find(']') == std::string::npos) {
      open_list = key;
    }
  }
  if (!open_list.empty()) {
    throw InputError(name, values[open_list].line,
                     "list of '" + open_list + "' is not closed with ']'");
  }
  return values;
}

double YamlNumber(const std::string& name, const YamlValue& value,
                  const std::string& key) {
  char* end = nullptr;
  const double number = std::strtod(value.text.c_str(), &end);
  if (value.text.empty() || *end != '\0' || !std::isfinite(number)) {
    throw InputError(name, value.line,
                     key + ": '" + PrintableField(value.text) +
                         "' is not a finite number");
  }
  return number;
}

GroundTruthSample ReadTruthRow(const CsvTable& table, const CsvTable::Row& row,
                               GroundTruthKind kind) {
  GroundTruthSample s;
  s.stamp = table.Int64(row, 0);
  s.position = {table.Double(row, 1), table.Double(row, 2),
                table.Double(row, 3)};
  if (kind == GroundTruthKind::kPosition) return s;
  const Eigen::Quaterniond q(table.Double(row, 4), table.Double(row, 5),
                             table.Double(row, 6), table.Double(row, 7));
  // The dataset prints six decimals: unit to about 1e-5.
  if (std::abs(q.norm() - 1.0) > 1e-3) {
    table.Fail(row.line, "attitude quaternion has norm " +
                             std::to_string(q.norm()) + ", not 1");
  }
  s.attitude = q.normalized();
  if (kind == GroundTruthKind::kPose) return s;
  for (int i = 0; i < 3; ++i) {
    s.velocity(i) = table.Double(row, 8 + i);
    s.gyro_bias(i) = table.Double(row, 11 + i);
    s.accel_bias(i) = table.Double(row, 14 + i);
  }
  return s;
}

// Of at least two samples.
double MedianPeriodNs(const std::vector<RecordedSample>& samples) {
  std::vector<std::int64_t> periods;
  for (size_t k = 1; k < samples.size(); ++k) {
    periods.push_back(samples[k].stamp - samples[k - 1].stamp);
  }
  std::nth_element(periods.begin(), periods.begin() + periods.size() / 2,
                   periods.end());
  return static_cast<double>(periods[periods.size() / 2]);
}

}  // namespace

const char* GroundTruthKindName(GroundTruthKind kind) {
  switch (kind) {
    case GroundTruthKind::kNone: return "none";
    case GroundTruthKind::kState: return "state";
    case GroundTruthKind::kPose: return "pose";
    case GroundTruthKind::kPosition: return "position";
  }
  return "";
}

SensorYaml ReadSensorYaml(std::istream& in, const std::string& name) {
  const std::map<std::string, YamlValue> values = ParseYamlSubset(in, name);
  SensorYaml sensor;
  const std::pair<const char*, double*> noise_keys[] = {
      {"gyroscope_noise_density", &sensor.noise.gyro_density},
      {"gyroscope_random_walk", &sensor.noise.gyro_random_walk},
      {"accelerometer_noise_density", &sensor.noise.accel_density},
      {"accelerometer_random_walk", &sensor.noise.accel_random_walk}};
  for (const auto& [key, target] : noise_keys) {
    const auto it = values.find(key);
    if (it == values.end()) {
      throw InputError(name, 0, std::string("missing key '") + key + "'");
    }
    *target = YamlNumber(name, it->second, key);
    if (!(*target > 0.0)) {
      throw InputError(name, it->second.line,
                       std::string(key) + " must be positive, got " +
                           PrintableField(it->second.text));
    }
  }
  if (const auto it = values.find("rate_hz"); it != values.end()) {
    sensor.rate_hz = YamlNumber(name, it->second, "rate_hz");
    if (!(sensor.rate_hz > 0.0)) {
      throw InputError(name, it->second.line, "rate_hz must be positive");
    }
  }
  if (const auto it = values.find("T_BS.data"); it != values.end()) {
    std::string list = it->second.text;
    const size_t open = list.find('[');
    const size_t close = list.rfind(']');
    if (open != 0 || close == std::string::npos) {
      throw InputError(name, it->second.line, "T_BS data must be a [list]");
    }
    list = list.substr(1, close - 1);
    std::vector<double> entries;
    size_t start = 0;
    for (;;) {
      const size_t comma = list.find(',', start);
      const YamlValue entry{TrimmedField(list.substr(start, comma - start)),
                            it->second.line};
      entries.push_back(YamlNumber(name, entry, "T_BS data"));
      if (comma == std::string::npos || entries.size() > 16) break;
      start = comma + 1;
    }
    if (entries.size() != 16) {
      throw InputError(name, it->second.line,
                       "T_BS data needs 16 numbers (4 x 4, row-major)");
    }
    const Eigen::Matrix4d t =
        Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(
            entries.data());
    const Eigen::Matrix3d c = t.topLeftCorner<3, 3>();
    if ((c.transpose() * c - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
        c.determinant() < 0.0 ||
        (t.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-12) {
      throw InputError(name, it->second.line,
                       "T_BS is not a rigid transformation");
    }
    sensor.body_from_sensor.quaternion() = Eigen::Quaterniond(c).normalized();
    sensor.body_from_sensor.vector(0) = t.topRightCorner<3, 1>();
  }
  return sensor;
}

std::vector<RecordedSample> ReadImuCsv(std::istream& in, const std::string& name,
                                       const AslReadOptions& options) {
  const CsvTable table(in, name);
  table.ExpectFieldCount(7);
  if (table.rows().size() < 2) table.Fail(0, "fewer than two IMU samples");
  std::vector<RecordedSample> samples;
  samples.reserve(table.rows().size());
  for (const CsvTable::Row& row : table.rows()) {
    RecordedSample s;
    s.stamp = table.Int64(row, 0);
    for (int i = 0; i < 3; ++i) {
      s.gyro(i) = table.Double(row, 1 + i);
      s.accel(i) = table.Double(row, 4 + i);
    }
    if (!samples.empty() && s.stamp <= samples.back().stamp) {
      table.Fail(row.line, "timestamp " + std::to_string(s.stamp) +
                               (s.stamp == samples.back().stamp
                                    ? " repeats the previous one"
                                    : " is before the previous one"));
    }
    samples.push_back(s);
  }
  const double median = MedianPeriodNs(samples);
  for (size_t k = 1; k < samples.size(); ++k) {
    const double gap = static_cast<double>(samples[k].stamp - samples[k - 1].stamp);
    if (gap > options.max_gap_periods * median) {
      table.Fail(table.rows()[k].line,
                 "IMU gap of " + std::to_string(gap * 1e-9) + " s (" +
                     std::to_string(gap / median) +
                     " sample periods) before this sample; at most " +
                     std::to_string(options.max_gap_periods) +
                     " are bridged (cut the log there)");
    }
  }
  return samples;
}

GroundTruth ReadGroundTruthCsv(std::istream& in, const std::string& name,
                               GroundTruthKind kind) {
  const CsvTable table(in, name);
  const size_t fields = kind == GroundTruthKind::kState  ? 17
                        : kind == GroundTruthKind::kPose ? 8
                                                         : 4;
  table.ExpectFieldCount(fields);
  GroundTruth truth;
  truth.kind = kind;
  truth.file = name;
  truth.samples.reserve(table.rows().size());
  for (const CsvTable::Row& row : table.rows()) {
    GroundTruthSample s = ReadTruthRow(table, row, kind);
    if (!truth.samples.empty() && s.stamp <= truth.samples.back().stamp) {
      table.Fail(row.line, "timestamp " + std::to_string(s.stamp) +
                               " is not after the previous one");
    }
    truth.samples.push_back(s);
  }
  return truth;
}

Recording ReadAslFolder(const std::string& dir, const AslReadOptions& options) {
  std::string folder = dir;
  while (folder.size() > 1 && folder.back() == '/') folder.pop_back();
  if (IsDirectory(folder + "/mav0")) folder += "/mav0";
  const std::string imu_file = folder + "/imu0/data.csv";
  const std::string yaml_file = folder + "/imu0/sensor.yaml";
  if (!IsDirectory(dir)) throw InputError(dir, 0, "not a folder");
  if (!IsFile(imu_file)) {
    throw InputError(dir, 0,
                     "no imu0/data.csv (expected the ASL layout: DIR/mav0/imu0/"
                     "data.csv or DIR/imu0/data.csv)");
  }
  if (!IsFile(yaml_file)) throw InputError(yaml_file, 0, "cannot open");
  Recording recording;
  recording.folder = folder;
  {
    std::ifstream in(yaml_file);
    if (!in) throw InputError(yaml_file, 0, "cannot open");
    recording.sensor = ReadSensorYaml(in, yaml_file);
  }
  {
    std::ifstream in(imu_file);
    if (!in) throw InputError(imu_file, 0, "cannot open");
    recording.samples = ReadImuCsv(in, imu_file, options);
  }
  recording.median_period = 1e-9 * MedianPeriodNs(recording.samples);
  const std::pair<const char*, GroundTruthKind> truths[] = {
      {"/state_groundtruth_estimate0/data.csv", GroundTruthKind::kState},
      {"/mocap0/data.csv", GroundTruthKind::kPose},
      {"/leica0/data.csv", GroundTruthKind::kPosition}};
  for (const auto& [file, kind] : truths) {
    const std::string path = folder + file;
    if (!IsFile(path)) continue;
    std::ifstream in(path);
    if (!in) throw InputError(path, 0, "cannot open");
    recording.truth = ReadGroundTruthCsv(in, path, kind);
    break;
  }
  return recording;
}

}  // namespace lieslam::imu
