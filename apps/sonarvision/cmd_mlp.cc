#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.h"
#include "sonarvision/core/atomic_file.h"
#include "sonarvision/core/error.h"
#include "sonarvision/eval/arff.h"
#include "sonarvision/eval/mlp_cv.h"

namespace sv::cli {
namespace {

struct MlpArgs {
  std::string data;
  std::string hidden = "a";
  double lr = 0.9;
  double momentum = 0.2;
  int epochs = 25;
  int folds = 10;
  std::int64_t seed = 1;
  std::int64_t mlp_seed = 0;
  bool json = false;
  bool decay = false;
  std::string model = "model.json";
};

void AddNetOptions(CLI::App* c, MlpArgs* a) {
  c->add_option("--hidden", a->hidden, "Hidden layers, Weka's -H (a = (attributes + classes) / 2)")
      ->capture_default_str();
  c->add_option("--lr", a->lr, "Learning rate (-L)")->capture_default_str();
  c->add_option("--momentum", a->momentum, "Momentum (-M)")->capture_default_str();
  c->add_option("--epochs", a->epochs, "Training epochs (-N)")->capture_default_str();
  c->add_option("--mlp-seed", a->mlp_seed, "The network's own seed (-S)")->capture_default_str();
  c->add_flag("--decay", a->decay, "Divide the learning rate by the epoch (-D)");
}

MlpConfig ConfigOf(const MlpArgs& a) {
  MlpConfig c;
  c.hidden = a.hidden;
  c.learning_rate = a.lr;
  c.momentum = a.momentum;
  c.epochs = a.epochs;
  c.seed = a.mlp_seed;
  c.decay = a.decay;
  c.Validate();
  return c;
}

std::string Fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

nlohmann::json ReportJson(const Evaluation& e, const Dataset& d) {
  nlohmann::json per_class = nlohmann::json::array();
  for (int c = 0; c < e.num_classes(); ++c) {
    per_class.push_back({{"class", d.class_attribute().values[static_cast<std::size_t>(c)]},
                         {"tp_rate", e.Recall(c)},
                         {"fp_rate", e.FalsePositiveRate(c)},
                         {"precision", e.Precision(c)},
                         {"recall", e.Recall(c)},
                         {"f_measure", e.FMeasure(c)},
                         {"roc_area", e.AreaUnderRoc(c)}});
  }
  return {{"percent_correct", e.PercentCorrect()},
          {"kappa", e.Kappa()},
          {"mean_absolute_error", e.MeanAbsoluteError()},
          {"root_mean_squared_error", e.RootMeanSquaredError()},
          {"relative_absolute_error", e.RelativeAbsoluteError()},
          {"root_relative_squared_error", e.RootRelativeSquaredError()},
          {"weighted_precision", e.WeightedPrecision()},
          {"weighted_recall", e.WeightedRecall()},
          {"weighted_f_measure", e.WeightedFMeasure()},
          {"weighted_auc", e.WeightedAreaUnderRoc()},
          {"instances", e.total_weight()},
          {"confusion_matrix", e.confusion()},
          {"per_class", per_class}};
}

void PrintWekaStyle(const Evaluation& e, const Dataset& d) {
  const double n = e.total_weight();
  const double correct = e.PercentCorrect() * n / 100.0;
  std::cout
      << "=== Stratified cross-validation ===\n\n"
      << "Correctly Classified Instances      " << correct << "    " << Fixed(e.PercentCorrect(), 4)
      << " %\n"
      << "Incorrectly Classified Instances    " << n - correct << "    "
      << Fixed(100.0 - e.PercentCorrect(), 4) << " %\n"
      << "Kappa statistic                     " << Fixed(e.Kappa(), 4) << "\n"
      << "Mean absolute error                 " << Fixed(e.MeanAbsoluteError(), 4) << "\n"
      << "Root mean squared error             " << Fixed(e.RootMeanSquaredError(), 4) << "\n"
      << "Relative absolute error            " << Fixed(e.RelativeAbsoluteError(), 4) << " %\n"
      << "Root relative squared error        " << Fixed(e.RootRelativeSquaredError(), 4) << " %\n"
      << "Total Number of Instances           " << n << "\n\n"
      << "=== Detailed Accuracy By Class ===\n\n"
      << "               TP Rate   FP Rate   Precision   Recall  F-Measure   ROC Area  Class\n";
  for (int c = 0; c < e.num_classes(); ++c) {
    std::cout << "                 " << Fixed(e.Recall(c), 3) << "     "
              << Fixed(e.FalsePositiveRate(c), 3) << "      " << Fixed(e.Precision(c), 3) << "     "
              << Fixed(e.Recall(c), 3) << "     " << Fixed(e.FMeasure(c), 3) << "      "
              << Fixed(e.AreaUnderRoc(c), 3) << "    "
              << d.class_attribute().values[static_cast<std::size_t>(c)] << "\n";
  }
  std::cout << "Weighted Avg.                                " << Fixed(e.WeightedPrecision(), 3)
            << "     " << Fixed(e.WeightedRecall(), 3) << "     " << Fixed(e.WeightedFMeasure(), 3)
            << "      " << Fixed(e.WeightedAreaUnderRoc(), 3) << "\n\n=== Confusion Matrix ===\n\n";
  for (int a = 0; a < e.num_classes(); ++a) {
    for (int b = 0; b < e.num_classes(); ++b) std::cout << " " << e.confusion()[a][b];
    std::cout << " | " << d.class_attribute().values[static_cast<std::size_t>(a)] << "\n";
  }
}

}  // namespace

void AddMlpCommands(CLI::App& app, Action* action) {
  CLI::App* mlp =
      app.add_subcommand("mlp", "Multilayer perceptrons, exactly as Weka 3.6 trains them");
  mlp->require_subcommand(1);

  auto cv = std::make_shared<MlpArgs>();
  CLI::App* c =
      mlp->add_subcommand("cv", "Stratified k-fold cross-validation (Weka's -x k -s seed)");
  c->add_option("data", cv->data, "ARFF or CSV file; the class is the last attribute")->required();
  AddNetOptions(c, cv.get());
  c->add_option("--folds", cv->folds, "Folds (-x)")->capture_default_str();
  c->add_option("--seed", cv->seed, "Seed of the fold assignment (-s)")->capture_default_str();
  c->add_flag("--json", cv->json, "Print the results as JSON");
  c->callback([=] {
    *action = [=] {
      const Dataset d = ReadDataset(cv->data);
      const MlpConfig cfg = ConfigOf(*cv);
      const auto res = CrossValidateMlp(d, cfg, {cfg.epochs}, cv->folds, cv->seed);
      const Evaluation& e = res.at(cfg.epochs).pooled;
      if (cv->json) {
        std::cout << ReportJson(e, d).dump(2) << "\n";
      } else {
        PrintWekaStyle(e, d);
      }
      return 0;
    };
  });

  auto tr = std::make_shared<MlpArgs>();
  CLI::App* t =
      mlp->add_subcommand("train", "Train on a whole data file and save the model (JSON)");
  t->add_option("data", tr->data, "ARFF or CSV file")->required();
  AddNetOptions(t, tr.get());
  t->add_option("--model", tr->model, "Model file to write")->capture_default_str();
  t->callback([=] {
    *action = [=] {
      const Dataset d = ReadDataset(tr->data);
      const Mlp net = Mlp::Train(d, ConfigOf(*tr));
      WriteFileAtomic(tr->model, net.ToJson());
      std::cout << "wrote " << tr->model << " (layers";
      for (int n : net.layers()) std::cout << " " << n;
      std::cout << ")\n";
      return 0;
    };
  });

  auto pr = std::make_shared<MlpArgs>();
  CLI::App* p = mlp->add_subcommand("predict", "Predict every row of a data file with a model");
  p->add_option("data", pr->data, "ARFF or CSV file with the training header")->required();
  p->add_option("--model", pr->model, "Model file")->capture_default_str();
  p->add_flag("--json", pr->json, "Print JSON");
  p->callback([=] {
    *action = [=] {
      std::ifstream in(pr->model);
      if (!in) throw InputError(pr->model + ": cannot open model file");
      std::stringstream ss;
      ss << in.rdbuf();
      const Mlp net = Mlp::FromJson(ss.str(), pr->model);
      const Dataset d = ReadDataset(pr->data);
      nlohmann::json rows = nlohmann::json::array();
      int correct = 0, known = 0;
      for (std::size_t i = 0; i < d.size(); ++i) {
        const auto dist = net.Distribution(d.rows[i]);
        nlohmann::json r = {{"row", i}, {"distribution", dist}};
        if (d.class_attribute().nominal) {
          const auto best =
              static_cast<std::size_t>(std::max_element(dist.begin(), dist.end()) - dist.begin());
          r["predicted"] = d.class_attribute().values[best];
          if (!Dataset::IsMissing(d.ClassValue(i))) {
            ++known;
            correct += best == static_cast<std::size_t>(d.ClassValue(i));
          }
        }
        rows.push_back(r);
      }
      if (pr->json) {
        std::cout << nlohmann::json{{"predictions", rows},
                                    {"correct", correct},
                                    {"labelled", known}}
                         .dump(2)
                  << "\n";
      } else {
        for (const auto& r : rows) std::cout << r.dump() << "\n";
        if (known) std::cout << correct << " of " << known << " correct\n";
      }
      return 0;
    };
  });
}

}  // namespace sv::cli
