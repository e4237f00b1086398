#!/usr/bin/env bash
# Regenerates data/weka/golden_examples.tsv: Weka 3.6's own `-x 10 -s 1` cross-validation
# figures on the example data sets of Debian's weka package (/usr/share/doc/weka/examples) that
# MultilayerPerceptron and `mlp cv` both take: a nominal class and no string attribute, so not
# cpu*.arff (numeric class) nor Reuters*.arff (string attributes). The small sets at the paper's
# learning rates 0.3 and 0.9 and at 25 and 500 epochs; the larger ones at 25 epochs only (one
# 500-epoch cross-validation of soybean.arff took Weka over 2 CPU minutes here, 10x the C++).
# supermarket.arff (4,627 x 217) is left out: one 25-epoch cross-validation of it had not
# finished after 2.5 CPU minutes.
# Columns as data/weka/golden.tsv: file, lr, epochs, percent correct, MAE, RAE, weighted F,
# weighted AUC, exactly as Weka prints them.
set -euo pipefail
cd "$(dirname "$0")/../data/weka"
jar=/usr/share/java/weka.jar
examples=/usr/share/doc/weka/examples
small=(weather.nominal.arff weather.numeric.arff contact-lenses.arff labor.arff iris.arff
       iris.2D.arff glass.arff breast-cancer.arff ionosphere.arff vote.arff)
large=(soybean.arff diabetes.arff segment-test.arff unbalanced.arff credit-g.arff
       segment-challenge.arff)
out=golden_examples.tsv.tmp
printf 'file\tlr\tepochs\tpercent_correct\tmae\trae\tweighted_f\tweighted_auc\n' > "$out"
run() {  # file lr epochs
  local txt pc mae rae wf wauc
  txt=$(java -cp "$jar" weka.classifiers.functions.MultilayerPerceptron -t "$examples/$1" \
        -x 10 -s 1 -L "$2" -M 0.2 -N "$3" -H a -i | sed -n '/Stratified cross-validation/,$p')
  pc=$(echo "$txt" | awk '/^Correctly Classified/ {print $5}')
  mae=$(echo "$txt" | awk '/^Mean absolute error/ {print $4}')
  rae=$(echo "$txt" | awk '/^Relative absolute error/ {print $4}')
  wf=$(echo "$txt" | awk '/^Weighted Avg/ {print $7}')
  wauc=$(echo "$txt" | awk '/^Weighted Avg/ {print $8}')
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$1" "$2" "$3" "$pc" "$mae" "$rae" "$wf" "$wauc" >> "$out"
  echo "$1 L $2 N $3: $pc % correct" >&2
}
for f in "${small[@]}"; do
  for p in "0.3 25" "0.9 25" "0.3 500" "0.9 500"; do run "$f" $p; done
done
for f in "${large[@]}"; do
  for p in "0.3 25" "0.9 25"; do run "$f" $p; done
done
mv "$out" golden_examples.tsv

# Weka's Experimenter (runs 1..10 of 10-fold CV, as scripts/make_weka_golden.sh runs it) on two
# example sets at both rates and 25 epochs, every fold: golden_examples_experimenter.tsv (the
# columns of golden_experimenter.tsv).
tmp=$(mktemp -d)
out=golden_examples_experimenter.tsv.tmp
printf 'file\tlr\tepochs\trun\tfold\ttrain\ttest\tpercent_correct\tmae\trae\tf_first\tf_weighted\tauc_first\tauc_weighted\n' > "$out"
for f in iris.arff glass.arff; do
  for lr in 0.3 0.9; do
    java -cp "$jar" weka.experiment.Experiment -r -L 1 -U 10 -T "$examples/$f" \
      -D "weka.experiment.CSVResultListener -O $tmp/r.csv" \
      -P weka.experiment.CrossValidationResultProducer -- -X 10 \
      -W weka.experiment.ClassifierSplitEvaluator -- \
      -W weka.classifiers.functions.MultilayerPerceptron -- -L "$lr" -M 0.2 -N 25 -H a >/dev/null 2>&1
    awk -F, -v f="$f" -v lr="$lr" '
      NR == 1 { for (k = 1; k <= NF; k++) col[$k] = k; next }
      { printf "%s\t%s\t25\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n", f, lr,
          $col["Key_Run"], $col["Key_Fold"], $col["Number_of_training_instances"],
          $col["Number_of_testing_instances"], $col["Percent_correct"], $col["Mean_absolute_error"],
          $col["Relative_absolute_error"], $col["F_measure"], $col["Weighted_avg_F_measure"],
          $col["Area_under_ROC"], $col["Weighted_avg_area_under_ROC"] }' "$tmp/r.csv" >> "$out"
    rm -f "$tmp/r.csv"
  done
done
rm -rf "$tmp"
mv "$out" golden_examples_experimenter.tsv
