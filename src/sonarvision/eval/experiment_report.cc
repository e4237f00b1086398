#include "sonarvision/eval/experiment_report.h"

#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "sonarvision/core/atomic_file.h"

namespace sv {
namespace {

std::string Fixed(double v, int decimals) {
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return std::string(b);
}

const CellSummary* FindCell(const ExperimentReport& rep, const std::string& dataset, double lr,
                            int epochs) {
  for (const auto& s : rep.cells) {
    if (s.dataset == dataset && s.lr == lr && s.epochs == epochs) return &s;
  }
  return nullptr;
}

// A table's first two rows: the epoch counts, and the separator.
void EpochsHeader(std::ostream& md, const std::vector<int>& epochs) {
  md << "| Maximum number of iterations |";
  for (int e : epochs) md << " " << e << " |";
  md << "\n|---|";
  for (std::size_t i = 0; i < epochs.size(); ++i) md << "---|";
  md << "\n";
}

void Introduction(std::ostream& md, const ExperimentConfig& c, const ExperimentReport& rep) {
  md << "# Experiment\n\n"
     << c.runs << " x " << c.folds << "-fold cross-validation (Weka's "
     << "Experimenter: run r uses Random(r)); momentum " << c.momentum << ", hidden '" << c.hidden
     << "'. Marks: corrected resampled t-test of percent correct against lr " << c.baseline_lr
     << " / " << c.baseline_epochs << " epochs at " << c.significance
     << " (v: significantly higher, *: lower).\n\n";
  if (!rep.missing_units.empty()) {
    md << "**Incomplete:** " << rep.missing_units.size() << " units missing.\n\n";
  }
}

// Percent correct (with its t-test mark) and its SD, a row pair per learning rate.
void SuccessRateTable(std::ostream& md, const ExperimentConfig& c, const ExperimentReport& rep,
                      const std::string& name) {
  md << "## " << name << ": success rate (%)\n\n";
  EpochsHeader(md, c.epochs);
  for (double lr : c.learning_rates) {
    md << "| Success rate (%) [LR = " << lr << "] |";
    for (int e : c.epochs) {
      const auto* s = FindCell(rep, name, lr, e);
      if (s && !s->mean.count("percent_correct")) s = nullptr;  // no unit of the cell found
      md << " "
         << (s ? Fixed(s->mean.at("percent_correct"), 2) +
                     (s->mark != ' ' ? std::string(" ") + s->mark : "")
               : "-")
         << " |";
    }
    md << "\n| Standard deviation (%) [LR = " << lr << "] |";
    for (int e : c.epochs) {
      const auto* s = FindCell(rep, name, lr, e);
      if (s && !s->sd.count("percent_correct")) s = nullptr;
      md << " " << (s ? Fixed(s->sd.at("percent_correct"), 2) : "-") << " |";
    }
    md << "\n";
  }
  md << "\n";
}

// The other metrics' means at one learning rate.
void StatisticsTable(std::ostream& md, const ExperimentConfig& c, const ExperimentReport& rep,
                     const std::string& name, double lr) {
  md << "## " << name << ", learning rate " << lr << ": statistics\n\n";
  EpochsHeader(md, c.epochs);
  const std::pair<const char*, const char*> rows[] = {
      {"f_weighted", "F-Measure (weighted)"},
      {"f_first", "F-Measure (first class)"},
      {"auc_weighted", "Area under ROC curve (weighted)"},
      {"mae", "Mean Absolute Error"},
      {"rae", "Relative Absolute Error (%)"}};
  for (const auto& [key, label] : rows) {
    md << "| " << label << " |";
    for (int e : c.epochs) {
      const auto* s = FindCell(rep, name, lr, e);
      const int dec = std::string(key) == "rae" ? 1 : 3;
      md << " " << (s && s->mean.count(key) ? Fixed(s->mean.at(key), dec) : "-") << " |";
    }
    md << "\n";
  }
  md << "\n";
}

std::string TablesMarkdown(const ExperimentConfig& c, const ExperimentReport& rep) {
  std::ostringstream md;
  Introduction(md, c, rep);
  for (std::size_t d = 0; d < c.datasets.size(); ++d) {
    const std::string name = c.datasets[d].stem().string();
    SuccessRateTable(md, c, rep, name);
    for (double lr : c.learning_rates) StatisticsTable(md, c, rep, name, lr);
  }
  return md.str();
}

std::string CellsCsv(const ExperimentReport& rep) {
  std::ostringstream csv;
  csv << "dataset,lr,epochs,metric,mean,sd,p_value_vs_baseline,mark\n";
  for (const auto& s : rep.cells) {
    for (const auto& [m, v] : s.mean) {
      csv << s.dataset << "," << s.lr << "," << s.epochs << "," << m << "," << v << ","
          << s.sd.at(m) << "," << s.p_value << "," << (s.mark == ' ' ? "" : std::string(1, s.mark))
          << "\n";
    }
  }
  return csv.str();
}

std::string ResultsJson(const ExperimentReport& rep) {
  nlohmann::json js = nlohmann::json::array();
  for (const auto& s : rep.cells) {
    nlohmann::json cj = {{"dataset", s.dataset},
                         {"lr", s.lr},
                         {"epochs", s.epochs},
                         {"p_value", s.p_value},
                         {"mark", std::string(1, s.mark)}};
    for (const auto& [m, v] : s.mean) {
      cj["mean"][m] = v;
      cj["sd"][m] = s.sd.at(m);
    }
    js.push_back(cj);
  }
  return nlohmann::json{{"cells", js}, {"missing_units", rep.missing_units}}.dump(2) + "\n";
}

}  // namespace

void WriteExperimentTables(const ExperimentConfig& c, const ExperimentReport& rep,
                           const std::filesystem::path& out) {
  const std::string md = TablesMarkdown(c, rep);
  const std::string csv = CellsCsv(rep);
  const std::string json = ResultsJson(rep);
  WriteFileAtomic(out / "tables.md", md);
  WriteFileAtomic(out / "cells.csv", csv);
  WriteFileAtomic(out / "results.json", json);
}

ExperimentReport WriteExperimentReport(const ExperimentConfig& c,
                                       const std::vector<std::filesystem::path>& dirs,
                                       const std::filesystem::path& out,
                                       const RocPictureWriter& draw_roc) {
  const ExperimentReport rep = SummariseExperiment(c, dirs);
  std::filesystem::create_directories(out);
  WriteExperimentTables(c, rep, out);
  for (const auto& [dataset, classes] : rep.roc) {
    const RocCurves curves(classes.begin(), classes.end());
    draw_roc("ROC, " + dataset + " (run 1, lr " + std::to_string(c.baseline_lr).substr(0, 4) +
                 ", " + std::to_string(c.baseline_epochs) + " epochs)",
             curves, out / ("roc_" + dataset + ".png"), out / ("roc_" + dataset + ".svg"));
  }
  return rep;
}

std::string ExperimentReportNote(const ExperimentReport& rep, const std::filesystem::path& out) {
  std::ostringstream note;
  if (rep.missing_units.empty()) {
    note << "wrote " << (out / "tables.md").string()
         << ", cells.csv, results.json and ROC pictures\n";
  } else {
    note << rep.missing_units.size() << " units still missing (other shards?); partial tables in "
         << (out / "tables.md").string() << "\n";
  }
  return note.str();
}

}  // namespace sv
