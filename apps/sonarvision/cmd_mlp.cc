#include <iostream>

#include "commands.h"
#include "sonarvision/core/atomic_file.h"
#include "sonarvision/eval/arff.h"
#include "sonarvision/eval/mlp_cv.h"
#include "sonarvision/eval/predictions.h"
#include "sonarvision/eval/weka_report.h"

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

int RunCv(const MlpArgs& a) {
  const Dataset d = ReadDataset(a.data);
  const MlpConfig cfg = ConfigOf(a);
  const auto res = CrossValidateMlp(d, cfg, {cfg.epochs}, a.folds, a.seed);
  const Evaluation& e = res.at(cfg.epochs).pooled;
  const std::vector<std::string>& classes = d.class_attribute().values;
  std::cout << (a.json ? CvReportJson(e, classes) : WekaCvReport(e, classes));
  return 0;
}

int RunTrain(const MlpArgs& a) {
  const Dataset d = ReadDataset(a.data);
  const Mlp net = Mlp::Train(d, ConfigOf(a));
  WriteFileAtomic(a.model, net.ToJson());
  std::cout << "wrote " << a.model << " (layers";
  for (int n : net.layers()) std::cout << " " << n;
  std::cout << ")\n";
  return 0;
}

int RunPredict(const MlpArgs& a) {
  const Mlp net = Mlp::Load(a.model);
  const Predictions p = PredictRows(net, ReadDataset(a.data));
  std::cout << (a.json ? PredictionsJson(p) : PredictionsText(p));
  return 0;
}

// A subcommand whose action runs `run` with its parsed arguments.
CLI::App* AddMlpSubcommand(CLI::App* mlp, Action* action, const std::string& name,
                           const std::string& help, const std::shared_ptr<MlpArgs>& args,
                           int (*run)(const MlpArgs&)) {
  CLI::App* c = mlp->add_subcommand(name, help);
  c->callback([=] { *action = [=] { return run(*args); }; });
  return c;
}

}  // namespace

void AddMlpCommands(CLI::App& app, Action* action) {
  CLI::App* mlp =
      app.add_subcommand("mlp", "Multilayer perceptrons, exactly as Weka 3.6 trains them");
  mlp->require_subcommand(1);

  auto cv = std::make_shared<MlpArgs>();
  CLI::App* c = AddMlpSubcommand(
      mlp, action, "cv", "Stratified k-fold cross-validation (Weka's -x k -s seed)", cv, RunCv);
  c->add_option("data", cv->data, "ARFF or CSV file; the class is the last attribute")->required();
  AddNetOptions(c, cv.get());
  c->add_option("--folds", cv->folds, "Folds (-x)")->capture_default_str();
  c->add_option("--seed", cv->seed, "Seed of the fold assignment (-s)")->capture_default_str();
  c->add_flag("--json", cv->json, "Print the results as JSON");

  auto tr = std::make_shared<MlpArgs>();
  CLI::App* t = AddMlpSubcommand(
      mlp, action, "train", "Train on a whole data file and save the model (JSON)", tr, RunTrain);
  t->add_option("data", tr->data, "ARFF or CSV file")->required();
  AddNetOptions(t, tr.get());
  t->add_option("--model", tr->model, "Model file to write")->capture_default_str();

  auto pr = std::make_shared<MlpArgs>();
  CLI::App* p = AddMlpSubcommand(mlp, action, "predict",
                                 "Predict every row of a data file with a model", pr, RunPredict);
  p->add_option("data", pr->data, "ARFF or CSV file with the training header")->required();
  p->add_option("--model", pr->model, "Model file")->capture_default_str();
  p->add_flag("--json", pr->json, "Print JSON");
}

}  // namespace sv::cli
