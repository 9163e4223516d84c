#include "gesture_learning/common/dataset.h"

#include "gesture_learning/common/legacy_yaml.h"
#include "gesture_learning/common/text_file.h"

#include <opencv2/core/persistence.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace fs = std::filesystem;

namespace gesture_learning::common {

namespace {

std::string readText(const std::string& path) {
  try {
    return readTextFile(path);
  } catch (const TextFileError& e) {
    throw DatasetError(e.what());
  }
}

std::vector<std::string> splitCsvLine(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) {
    cell.erase(0, cell.find_first_not_of(" \t"));
    cell.erase(cell.find_last_not_of(" \t\r") + 1);
    cells.push_back(cell);
  }
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

}  // namespace

void checkMatrixNode(const cv::FileNode& node, const std::string& where) {
  if (!node.isMap()) throw DatasetError(where + " is not an opencv-matrix");
  if (!node["rows"].isInt() || !node["cols"].isInt()) throw DatasetError(where + ": rows and cols must be integers");
  const int rows = static_cast<int>(node["rows"]);
  const int cols = static_cast<int>(node["cols"]);
  if (rows <= 0 || cols <= 0)
    throw DatasetError(where + " has rows=" + std::to_string(rows) + " cols=" + std::to_string(cols) +
                       " (must be positive)");
  const cv::FileNode data = node["data"];
  if (!data.isSeq()) throw DatasetError(where + ": data is not a list");
  // In 64 bits: rows * cols overflows int (65536 x 65536 is 0), and OpenCV allocates before it reads the data.
  const long long declared = static_cast<long long>(rows) * cols;
  if (static_cast<long long>(data.size()) != declared)
    throw DatasetError(where + " declares " + std::to_string(rows) + "x" + std::to_string(cols) + " = " +
                       std::to_string(declared) + " values but its data holds " + std::to_string(data.size()));
}

cv::Mat readMatrix(const std::string& path) {
  const std::string text = readText(path);
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) throw DatasetError(path + ": file is empty");
  if (text.rfind("%YAML", 0) != 0) throw DatasetError(path + ": not an OpenCV FileStorage YAML file (no %YAML header)");
  // checked before FileStorage parses it by recursion (text_file.h)
  const std::string nesting = nestingProblem(text);
  if (!nesting.empty()) throw DatasetError(path + ": " + nesting);
  const std::string canonical = normaliseLegacyOpenCvYaml(text, path);

  cv::Mat mat;
  try {
    cv::FileStorage fs(canonical, cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
    if (!fs.isOpened()) throw DatasetError(path + ": FileStorage could not parse it");
    const cv::FileNode node = fs["mat"];
    if (node.empty() || node.isNone()) throw DatasetError(path + ": no 'mat' node");
    if (!node.isMap()) throw DatasetError(path + ": 'mat' is not an opencv-matrix");
    checkMatrixNode(node, path + ": 'mat'");
    node >> mat;
  } catch (const DatasetError&) {
    throw;
  } catch (const std::exception& e) {  // cv::Exception, and std::length_error for some malformed tags
    throw DatasetError(path + ": FileStorage error: " + e.what());
  }
  if (mat.empty()) throw DatasetError(path + ": 'mat' is empty");
  cv::Mat asDouble;
  mat.convertTo(asDouble, CV_64F);
  if (!cv::checkRange(asDouble, true)) throw DatasetError(path + ": 'mat' holds NaN or infinite values");
  return mat;
}

void writeMatrix(const std::string& path, const cv::Mat& mat) {
  if (mat.empty()) throw DatasetError(path + ": refusing to write an empty matrix");
  if (mat.channels() != 1) throw DatasetError(path + ": only single-channel matrices are supported");
  cv::FileStorage fs(path, cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
  if (!fs.isOpened()) throw DatasetError(path + ": cannot open for writing");
  fs << "mat" << mat;
}

std::vector<std::string> Dataset::classNames() const {
  std::vector<std::string> names;
  for (const auto& e : entries)
    if (std::find(names.begin(), names.end(), e.label) == names.end()) names.push_back(e.label);
  return names;
}

Dataset readDataset(const std::string& folder) {
  std::error_code ec;  // error-code overloads: a name too long or a symlink loop is a DatasetError, not an abort
  if (!fs::is_directory(folder, ec)) throw DatasetError(folder + ": not a folder" + (ec ? " (" + ec.message() + ")" : ""));
  const std::string csvPath = (fs::path(folder) / "labels.csv").string();
  std::istringstream csv(readText(csvPath));

  std::string line;
  if (!std::getline(csv, line)) throw DatasetError(csvPath + ": empty (expected header 'file,label[,split]')");
  const auto header = splitCsvLine(line);
  const bool hasSplit = header.size() == 3 && header[2] == "split";
  if (header.size() < 2 || header[0] != "file" || header[1] != "label" || (header.size() == 3 && !hasSplit) ||
      header.size() > 3)
    throw DatasetError(csvPath + ": line 1: header must be 'file,label' or 'file,label,split', got '" + line + "'");

  Dataset ds;
  ds.folder = folder;
  std::set<std::string> seen;
  for (int lineNo = 2; std::getline(csv, line); ++lineNo) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const auto cells = splitCsvLine(line);
    const std::string where = csvPath + ": line " + std::to_string(lineNo);
    if (cells.size() != header.size())
      throw DatasetError(where + ": expected " + std::to_string(header.size()) + " columns, got " +
                         std::to_string(cells.size()));
    DatasetEntry e{cells[0], cells[1], hasSplit ? cells[2] : ""};
    if (e.file.empty()) throw DatasetError(where + ": empty file name");
    if (e.label.empty()) throw DatasetError(where + ": empty label for '" + e.file + "'");
    if (hasSplit && e.split != "train" && e.split != "test")
      throw DatasetError(where + ": split must be 'train' or 'test', got '" + e.split + "'");
    if (!seen.insert(e.file).second) throw DatasetError(where + ": '" + e.file + "' is listed twice");
    const std::string matrixPath = (fs::path(folder) / e.file).string();
    if (!fs::exists(matrixPath, ec))
      throw DatasetError(where + ": names missing file '" + e.file + "'" + (ec ? " (" + ec.message() + ")" : ""));
    ds.matrices.push_back(readMatrix(matrixPath));
    ds.entries.push_back(e);
  }
  if (ds.entries.empty()) throw DatasetError(csvPath + ": lists no matrices");
  return ds;
}

void writeDataset(const std::string& folder, const std::vector<DatasetEntry>& entries,
                  const std::vector<cv::Mat>& matrices) {
  if (entries.size() != matrices.size())
    throw DatasetError(folder + ": " + std::to_string(entries.size()) + " entries but " +
                       std::to_string(matrices.size()) + " matrices");
  fs::create_directories(folder);
  const bool withSplit = std::any_of(entries.begin(), entries.end(), [](const auto& e) { return !e.split.empty(); });
  for (std::size_t i = 0; i < entries.size(); ++i) {
    if (entries[i].label.find(',') != std::string::npos)
      throw DatasetError(folder + ": label '" + entries[i].label + "' contains a comma");
    writeMatrix((fs::path(folder) / entries[i].file).string(), matrices[i]);
  }
  // labels.csv last, through a temporary file: a folder with a labels.csv is always complete.
  const fs::path csvPath = fs::path(folder) / "labels.csv";
  const fs::path tmp = fs::path(folder) / "labels.csv.tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw DatasetError(tmp.string() + ": cannot open for writing");
    out << (withSplit ? "file,label,split\n" : "file,label\n");
    for (const auto& e : entries) out << e.file << ',' << e.label << (withSplit ? "," + e.split : "") << '\n';
  }
  fs::rename(tmp, csvPath);
}

}  // namespace gesture_learning::common
