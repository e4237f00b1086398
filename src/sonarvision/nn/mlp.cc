#include "sonarvision/nn/mlp.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "sonarvision/core/error.h"
#include "sonarvision/nn/java_random.h"

namespace sv {

void MlpConfig::Validate() const {
  if (!(learning_rate > 0.0 && learning_rate <= 1.0)) throw InputError("--lr: must be in (0, 1]");
  if (!(momentum >= 0.0 && momentum <= 1.0)) throw InputError("--momentum: must be in [0, 1]");
  if (epochs < 0 || epochs > 100000000) throw InputError("--epochs: must be in [0, 1e8]");
}

std::vector<int> Mlp::HiddenSizes(const std::string& spec, int inputs, int outputs) {
  std::vector<int> out;
  std::stringstream ss(spec);
  std::string item;
  while (std::getline(ss, item, ',')) {
    item.erase(std::remove_if(item.begin(), item.end(), [](char c) { return c == ' '; }),
               item.end());
    int v;
    if (item == "a") {
      v = (inputs + outputs) / 2;
    } else if (item == "i") {
      v = inputs;
    } else if (item == "o") {
      v = outputs;
    } else if (item == "t") {
      v = inputs + outputs;
    } else {
      std::size_t pos = 0;
      try {
        v = std::stoi(item, &pos);
      } catch (const std::exception&) {
        pos = 0;
      }
      if (item.empty() || pos != item.size() || v < 0) {
        throw InputError("--hidden: '" + spec +
                         "': expected numbers or a, i, o, t separated by commas");
      }
    }
    if (v > 0) out.push_back(v);  // as Weka: a layer of 0 units is no layer
  }
  return out;
}

namespace {
inline double Sigmoid(double net) {
  if (net < -45) return 0.0;
  if (net > 45) return 1.0;
  return 1.0 / (1.0 + std::exp(-net));
}
}  // namespace

std::vector<double> Mlp::Inputs(const std::vector<double>& row) const {
  std::vector<double> x(columns_.size());
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    const Column& col = columns_[c];
    const double raw = row[static_cast<std::size_t>(col.attribute)];
    if (Dataset::IsMissing(raw)) {
      x[c] = 0.0;  // a missing value is input 0
      continue;
    }
    const double v = col.value >= 0 ? (raw == col.value ? 1.0 : 0.0) : raw;
    x[c] = col.range != 0.0 ? (v - col.base) / col.range : v - col.base;
  }
  return x;
}

void Mlp::Forward(const std::vector<double>& input, std::vector<std::vector<double>>* act) const {
  act->resize(layers_.size());
  (*act)[0] = input;
  for (std::size_t l = 0; l + 1 < layers_.size(); ++l) {
    const auto& W = weights_[l];
    const auto& a = (*act)[l];
    auto& next = (*act)[l + 1];
    next.resize(W.size());
    const bool linear = numeric_class_ && l + 2 == layers_.size();
    for (std::size_t j = 0; j < W.size(); ++j) {
      const auto& w = W[j];
      double net = w[0];
      for (std::size_t i = 0; i < a.size(); ++i) net += a[i] * w[i + 1];
      next[j] = linear ? net : Sigmoid(net);
    }
  }
}

Mlp Mlp::Prepare(const Dataset& data, const MlpConfig& config, const std::vector<std::size_t>& idx,
                 std::vector<std::vector<double>>* Xp, std::vector<double>* Yp,
                 std::vector<double>* Wp) {
  Mlp m;
  m.class_index_ = data.class_index;
  m.num_attributes_ = static_cast<int>(data.attributes.size());
  m.numeric_class_ = !data.class_attribute().nominal;
  // NominalToBinary, then the normalisation ranges.
  for (int a = 0; a < m.num_attributes_; ++a) {
    if (a == data.class_index) continue;
    const Attribute& att = data.attributes[static_cast<std::size_t>(a)];
    if (att.nominal && config.nominal_to_binary && att.NumValues() > 2) {
      for (int v = 0; v < att.NumValues(); ++v) m.columns_.push_back({a, v, 0.0, 1.0});
    } else {
      m.columns_.push_back({a, -1, 0.0, 1.0});
    }
  }
  auto column_value = [&](const Column& c, std::size_t row) {
    const double raw = data.rows[row][static_cast<std::size_t>(c.attribute)];
    if (Dataset::IsMissing(raw) || c.value < 0) return raw;
    return raw == c.value ? 1.0 : 0.0;
  };
  for (Column& c : m.columns_) {
    if (!config.normalize_attributes) {
      c.base = 0.0;
      c.range = 1.0;
      continue;
    }
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (std::size_t r : idx) {
      const double v = column_value(c, r);
      if (Dataset::IsMissing(v)) continue;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    if (lo > hi) lo = hi = 0.0;
    c.base = (hi + lo) / 2;
    c.range = (hi - lo) / 2;
  }
  const int K = data.NumClasses();
  if (m.numeric_class_ && config.normalize_numeric_class) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (std::size_t r : idx) {
      lo = std::min(lo, data.ClassValue(r));
      hi = std::max(hi, data.ClassValue(r));
    }
    m.class_base_ = (hi + lo) / 2;
    m.class_range_ = (hi - lo) / 2;
  }
  // ZeroR fallback: Laplace-smoothed class frequencies.
  m.zero_r_.assign(static_cast<std::size_t>(K), 1.0);
  double total = K;
  if (!m.numeric_class_) {
    for (std::size_t r : idx) {
      m.zero_r_[static_cast<std::size_t>(data.ClassValue(r))] += data.weights[r];
      total += data.weights[r];
    }
    for (double& z : m.zero_r_) z /= total;
  }
  // Topology and initial weights, in Weka's order: output biases, hidden biases (layer by
  // layer), then connections layer by layer (outer: source unit, inner: target unit).
  const int inputs = static_cast<int>(m.columns_.size());
  m.layers_.push_back(inputs);
  for (int h : HiddenSizes(config.hidden, inputs, K)) m.layers_.push_back(h);
  m.layers_.push_back(K);
  const std::size_t L = m.layers_.size() - 1;  // weight layers
  m.weights_.resize(L);
  for (std::size_t l = 0; l < L; ++l) {
    m.weights_[l].assign(static_cast<std::size_t>(m.layers_[l + 1]),
                         std::vector<double>(static_cast<std::size_t>(m.layers_[l]) + 1, 0.0));
  }
  // Preprocessed training inputs and targets.
  auto& X = *Xp;
  auto& Y = *Yp;
  auto& Wt = *Wp;
  X.clear();
  Y.clear();
  Wt.clear();
  for (std::size_t r : idx) {
    X.push_back(m.Inputs(data.rows[r]));
    double y = data.ClassValue(r);
    if (m.numeric_class_ && config.normalize_numeric_class) {
      y = m.class_range_ != 0.0 ? (y - m.class_base_) / m.class_range_ : y - m.class_base_;
    }
    Y.push_back(y);
    Wt.push_back(data.weights[r]);
  }
  return m;
}

Mlp Mlp::Train(const Dataset& data, const MlpConfig& config,
               const std::function<void(int, const Mlp&)>& epoch_callback) {
  config.Validate();
  if (data.class_index < 0 || data.class_index >= static_cast<int>(data.attributes.size())) {
    throw InputError("mlp: the data set has no class attribute");
  }
  // Drop instances with a missing class.
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < data.size(); ++i) {
    if (!Dataset::IsMissing(data.ClassValue(i))) order.push_back(i);
  }
  if (order.empty()) throw InputError("mlp: no training instance has a class value");
  double rate = config.learning_rate;
  for (;;) {
    // Weka: Random(seed), shuffle once, then the weights from the same stream.
    JavaRandom rnd(config.seed);
    std::vector<std::size_t> idx = order;
    for (std::size_t j = idx.size() - 1; j > 0; --j) {
      const auto k = static_cast<std::size_t>(rnd.NextInt(static_cast<std::int32_t>(j + 1)));
      std::swap(idx[j], idx[k]);
    }
    std::vector<std::vector<double>> X;
    std::vector<double> Y, Wt;
    Mlp m = Prepare(data, config, idx, &X, &Y, &Wt);
    m.learning_rate_used_ = rate;
    const int K = data.NumClasses();
    if (m.layers_.size() < 2 || K < 1) throw InternalError("mlp: no output layer");
    const auto L = static_cast<std::size_t>(std::max(1, static_cast<int>(m.layers_.size()) - 1));
    auto draw = [&] { return rnd.NextDouble() * 0.1 - 0.05; };
    for (auto& unit : m.weights_[L - 1]) unit[0] = draw();
    for (std::size_t l = 0; l + 1 < L; ++l) {
      for (auto& unit : m.weights_[l]) unit[0] = draw();
    }
    for (std::size_t l = 0; l < L; ++l) {
      for (int i = 0; i < m.layers_[l]; ++i) {
        for (auto& unit : m.weights_[l]) unit[static_cast<std::size_t>(i) + 1] = draw();
      }
    }
    // Online backpropagation with momentum, on flat arrays: per weight layer l, unit j's
    // weights are W[l][j * (fan_in + 1) + 0 .. fan_in] (bias first), as Weka orders them.
    std::vector<std::vector<double>> W(L), dW(L), act(L + 1), delta(L + 1);
    std::vector<std::size_t> fan(L);
    for (std::size_t l = 0; l < L; ++l) {
      fan[l] = static_cast<std::size_t>(m.layers_[l]) + 1;
      for (const auto& unit : m.weights_[l]) W[l].insert(W[l].end(), unit.begin(), unit.end());
      dW[l].assign(W[l].size(), 0.0);
    }
    for (std::size_t l = 0; l <= L; ++l) {
      act[l].resize(static_cast<std::size_t>(m.layers_[l]));
      delta[l].resize(static_cast<std::size_t>(m.layers_[l]));
    }
    auto sync = [&] {  // flat weights back into the model's layout
      for (std::size_t l = 0; l < L; ++l) {
        for (std::size_t j = 0; j < m.weights_[l].size(); ++j) {
          std::copy(W[l].begin() + static_cast<long>(j * fan[l]),
                    W[l].begin() + static_cast<long>((j + 1) * fan[l]), m.weights_[l][j].begin());
        }
      }
    };
    const bool numeric = m.numeric_class_;
    bool diverged = false;
    for (int epoch = 1; epoch <= config.epochs; ++epoch) {
      double err = 0.0, wsum = 0.0;
      for (std::size_t n = 0; n < X.size(); ++n) {
        // Forward: net = bias + sum of input * weight, in connection order.
        for (std::size_t l = 0; l < L; ++l) {
          const double* w = W[l].data();
          const double* a = l == 0 ? X[n].data() : act[l].data();
          const std::size_t fi = fan[l] - 1;
          const bool linear = numeric && l + 1 == L;
          // Every unit's sum keeps Weka's order (bias, then inputs in order); the units are
          // interleaved so that their independent chains overlap (same bits, more speed).
          double* net = act[l + 1].data();
          const std::size_t units = act[l + 1].size();
          const std::size_t f = fan[l];
          for (std::size_t j = 0; j < units; ++j) net[j] = w[j * f];
          for (std::size_t i = 0; i < fi; ++i) {
            const double ai = a[i];
            for (std::size_t j = 0; j < units; ++j) net[j] += ai * w[j * f + i + 1];
          }
          if (!linear) {
            for (std::size_t j = 0; j < units; ++j) net[j] = Sigmoid(net[j]);
          }
        }
        const auto& out = act[L];
        for (int k = 0; k < K; ++k) {
          const double o = out[static_cast<std::size_t>(k)];
          const double t = numeric ? Y[n] : (k == static_cast<int>(Y[n]) ? 1.0 : 0.0);
          delta[L][static_cast<std::size_t>(k)] = numeric ? (t - o) : (t - o) * o * (1.0 - o);
          err += (t - o) * (t - o) / K * Wt[n];
        }
        wsum += Wt[n];
        // Hidden deltas from the pre-update weights.
        for (std::size_t l = L - 1; l >= 1; --l) {
          const double* w = W[l].data();
          const std::size_t units = act[l + 1].size();
          for (std::size_t j = 0; j < delta[l].size(); ++j) {
            double s = 0.0;
            for (std::size_t k = 0; k < units; ++k) s += delta[l + 1][k] * w[k * fan[l] + j + 1];
            const double a = act[l][j];
            delta[l][j] = a * (1.0 - a) * s;
          }
        }
        double lr = rate * Wt[n];
        if (config.decay) lr /= epoch;
        const double mom = config.momentum;
        for (std::size_t l = 0; l < L; ++l) {
          const double* a = l == 0 ? X[n].data() : act[l].data();
          const std::size_t fi = fan[l] - 1;
          double* w = W[l].data();
          double* dw = dW[l].data();
          for (std::size_t j = 0; j < act[l + 1].size(); ++j, w += fan[l], dw += fan[l]) {
            const double lte = lr * delta[l + 1][j];
            double c = lte + mom * dw[0];
            w[0] += c;
            dw[0] = c;
            for (std::size_t i = 0; i < fi; ++i) {
              c = lte * a[i];
              c += mom * dw[i + 1];
              w[i + 1] += c;
              dw[i + 1] = c;
            }
          }
        }
      }
      err /= wsum;
      if (!std::isfinite(err)) {
        diverged = true;
        break;
      }
      m.epochs_trained_ = epoch;
      if (epoch_callback) {
        sync();
        epoch_callback(epoch, m);
      }
    }
    sync();
    if (!diverged || !config.reset) return m;
    rate /= 2;  // as Weka: start again with half the learning rate
  }
}

std::vector<double> Mlp::Distribution(const std::vector<double>& row) const {
  if (static_cast<int>(row.size()) != num_attributes_) {
    throw InputError("mlp: a row has " + std::to_string(row.size()) +
                     " values, the model expects " + std::to_string(num_attributes_));
  }
  std::vector<std::vector<double>> act;
  Forward(Inputs(row), &act);
  const auto& out = act.back();
  if (numeric_class_) {
    return {out[0] * (class_range_ != 0.0 ? class_range_ : 1.0) + class_base_};
  }
  double sum = 0.0;
  for (double o : out) sum += o;
  if (!(sum > 0.0)) return zero_r_;
  std::vector<double> p(out.size());
  for (std::size_t k = 0; k < out.size(); ++k) p[k] = out[k] / sum;
  return p;
}

std::string Mlp::ToJson() const {
  nlohmann::json j;
  j["format"] = "sonarvision-mlp";
  j["version"] = 1;
  j["layers"] = layers_;
  nlohmann::json cols = nlohmann::json::array();
  for (const Column& c : columns_) {
    cols.push_back(
        {{"attribute", c.attribute}, {"value", c.value}, {"base", c.base}, {"range", c.range}});
  }
  j["columns"] = cols;
  j["numeric_class"] = numeric_class_;
  j["class_index"] = class_index_;
  j["num_attributes"] = num_attributes_;
  j["class_base"] = class_base_;
  j["class_range"] = class_range_;
  j["zero_r"] = zero_r_;
  j["epochs_trained"] = epochs_trained_;
  j["learning_rate_used"] = learning_rate_used_;
  j["weights"] = weights_;
  return j.dump(1) + "\n";
}

Mlp Mlp::FromJson(const std::string& text, const std::string& source) {
  auto bad = [&](const std::string& why) -> InputError { return InputError(source + ": " + why); };
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw bad(std::string("not valid JSON (") + e.what() + ")");
  }
  try {
    if (!j.is_object() || j.value("format", "") != "sonarvision-mlp") {
      throw bad("not a sonarvision MLP model (field 'format')");
    }
    if (j.at("version").get<int>() != 1) throw bad("unsupported model version (field 'version')");
    Mlp m;
    m.layers_ = j.at("layers").get<std::vector<int>>();
    if (m.layers_.size() < 2) throw bad("field 'layers': need at least inputs and outputs");
    for (int n : m.layers_) {
      if (n < 1 || n > 100000) throw bad("field 'layers': sizes must be in [1, 100000]");
    }
    m.num_attributes_ = j.at("num_attributes").get<int>();
    m.class_index_ = j.at("class_index").get<int>();
    if (m.class_index_ < 0 || m.class_index_ >= m.num_attributes_)
      throw bad("field 'class_index': out of range");
    for (const auto& c : j.at("columns")) {
      Column col{c.at("attribute").get<int>(), c.at("value").get<int>(), c.at("base").get<double>(),
                 c.at("range").get<double>()};
      if (col.attribute < 0 || col.attribute >= m.num_attributes_ ||
          col.attribute == m.class_index_) {
        throw bad("field 'columns': attribute index out of range");
      }
      m.columns_.push_back(col);
    }
    if (static_cast<int>(m.columns_.size()) != m.layers_.front()) {
      throw bad("field 'columns': " + std::to_string(m.columns_.size()) + " columns for " +
                std::to_string(m.layers_.front()) + " inputs");
    }
    m.numeric_class_ = j.at("numeric_class").get<bool>();
    m.class_base_ = j.at("class_base").get<double>();
    m.class_range_ = j.at("class_range").get<double>();
    m.zero_r_ = j.at("zero_r").get<std::vector<double>>();
    m.epochs_trained_ = j.value("epochs_trained", 0);
    m.learning_rate_used_ = j.value("learning_rate_used", 0.0);
    m.weights_ = j.at("weights").get<std::vector<std::vector<std::vector<double>>>>();
    if (m.weights_.size() + 1 != m.layers_.size())
      throw bad("field 'weights': wrong number of layers");
    for (std::size_t l = 0; l < m.weights_.size(); ++l) {
      if (static_cast<int>(m.weights_[l].size()) != m.layers_[l + 1]) {
        throw bad("field 'weights': layer " + std::to_string(l) + " has the wrong number of units");
      }
      for (const auto& u : m.weights_[l]) {
        if (static_cast<int>(u.size()) != m.layers_[l] + 1) {
          throw bad("field 'weights': layer " + std::to_string(l) +
                    " has a unit with the wrong fan-in");
        }
        for (double w : u) {
          if (!std::isfinite(w)) throw bad("field 'weights': a weight is not finite");
        }
      }
    }
    if (!m.numeric_class_ && static_cast<int>(m.zero_r_.size()) != m.layers_.back()) {
      throw bad("field 'zero_r': one value per class expected");
    }
    return m;
  } catch (const nlohmann::json::exception& e) {
    throw bad(std::string("malformed model (") + e.what() + ")");
  }
}

}  // namespace sv
