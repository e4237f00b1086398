#!/usr/bin/env bash
# Regenerates data/weka/golden.tsv: Weka 3.6's own cross-validation figures for the fixture
# data sets (needs the Debian package weka). Columns: file, L, N, percent correct, MAE, RAE,
# weighted F, weighted AUC, exactly as Weka prints them. Then the Experimenter's golden files,
# and golden_examples.tsv (scripts/make_weka_examples_golden.sh).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
cd "$here/../data/weka"
jar=/usr/share/java/weka.jar
out=golden.tsv.tmp
printf 'file\tlr\tepochs\tpercent_correct\tmae\trae\tweighted_f\tweighted_auc\n' > "$out"
for f in us60.arff img100.arff mixed90.arff; do
  for p in "0.9 25" "0.3 25" "0.3 100" "0.9 200"; do
    set -- $p
    txt=$(java -cp "$jar" weka.classifiers.functions.MultilayerPerceptron -t "$f" -x 10 -s 1 \
          -L "$1" -M 0.2 -N "$2" -H a -i | sed -n '/Stratified cross-validation/,$p')
    pc=$(echo "$txt" | awk '/^Correctly Classified/ {print $5}')
    mae=$(echo "$txt" | awk '/^Mean absolute error/ {print $4}')
    rae=$(echo "$txt" | awk '/^Relative absolute error/ {print $4}')
    wf=$(echo "$txt" | awk '/^Weighted Avg/ {print $7}')
    wauc=$(echo "$txt" | awk '/^Weighted Avg/ {print $8}')
    printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$f" "$1" "$2" "$pc" "$mae" "$rae" "$wf" "$wauc" >> "$out"
  done
done
mv "$out" golden.tsv

# The Experimenter's mean percent correct over runs 1..10 (-s r). With 60 instances the ten
# folds are equal, so the mean of the pooled CLI figures equals the mean over the 100 folds.
out=golden_runs.tsv.tmp
printf 'file\tlr\tepochs\tmean_percent_correct\n' > "$out"
for p in "0.9 25" "0.3 100"; do
  set -- $p
  m=$(for s in 1 2 3 4 5 6 7 8 9 10; do
        java -cp "$jar" weka.classifiers.functions.MultilayerPerceptron -t us60.arff -x 10 -s "$s" \
          -L "$1" -M 0.2 -N "$2" -H a | sed -n '/Stratified cross-validation/,$p' |
          awk '/^Correctly Classified/ {print $5}'
      done | awk '{s += $1; n++} END {printf "%.4f", s / n}')
  printf 'us60.arff\t%s\t%s\t%s\n' "$1" "$2" "$m" >> "$out"
done
mv "$out" golden_runs.tsv

# Weka's Experimenter itself (weka.experiment.Experiment, CrossValidationResultProducer, runs
# 1..10 of 10-fold CV), per fold: golden_experimenter.tsv. Then its testers on Percent_correct,
# each scheme against the paper's baseline (L 0.9, N 25): PairedCorrectedTTester (the
# Experimenter's default) and the standard PairedTTester, into golden_ttests.tsv.
schemes=("0.9 25" "0.3 25" "0.3 100" "0.9 200")
tmp=$(mktemp -d)
out=golden_experimenter.tsv.tmp
printf 'file\tlr\tepochs\trun\tfold\ttrain\ttest\tpercent_correct\tmae\trae\tf_first\tf_weighted\tauc_first\tauc_weighted\n' > "$out"
tt=golden_ttests.tsv.tmp
printf 'file\tlr\tepochs\tbase_lr\tbase_epochs\ttest\tbase_mean\tmean\tmark\n' > "$tt"
for f in us60.arff img100.arff mixed90.arff; do
  i=0
  for p in "${schemes[@]}"; do
    set -- $p
    java -cp "$jar" weka.experiment.Experiment -r -L 1 -U 10 -T "$f" \
      -D "weka.experiment.CSVResultListener -O $tmp/$i.csv" \
      -P weka.experiment.CrossValidationResultProducer -- -X 10 \
      -W weka.experiment.ClassifierSplitEvaluator -- \
      -W weka.classifiers.functions.MultilayerPerceptron -- -L "$1" -M 0.2 -N "$2" -H a >/dev/null 2>&1
    awk -F, -v f="$f" -v lr="$1" -v ep="$2" '
      NR == 1 { for (k = 1; k <= NF; k++) col[$k] = k; next }
      { printf "%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n", f, lr, ep,
          $col["Key_Run"], $col["Key_Fold"], $col["Number_of_training_instances"],
          $col["Number_of_testing_instances"], $col["Percent_correct"], $col["Mean_absolute_error"],
          $col["Relative_absolute_error"], $col["F_measure"], $col["Weighted_avg_F_measure"],
          $col["Area_under_ROC"], $col["Weighted_avg_area_under_ROC"] }' "$tmp/$i.csv" >> "$out"
    i=$((i + 1))
  done
  # base:other pairs (indices into the schemes): each against the paper's baseline, and the
  # baseline against the 200-epoch scheme (so that a higher mean, 'v', is tested too).
  for pair in 0:1 0:2 0:3 3:0; do
    b=${pair%:*}
    o=${pair#*:}
    (cat "$tmp/$b.csv"; tail -n +2 "$tmp/$o.csv") > "$tmp/pair.csv"
    java -cp "$jar" weka.core.converters.CSVLoader "$tmp/pair.csv" > "$tmp/pair.arff" 2>/dev/null
    set -- ${schemes[$b]}
    base_lr=$1
    base_ep=$2
    set -- ${schemes[$o]}
    for tester in PairedCorrectedTTester PairedTTester; do
      # The CSV table's row: dataset, base mean, other mean, 'mark' (blank written as -).
      row=$(java -cp "$jar" weka.experiment.$tester -t "$tmp/pair.arff" -D 1 -R 2 -F 3 -G 4,5 \
              -c 13 -b 1 -S 0.05 -csv 2>/dev/null |
            awk -F, 'NF == 4 && $1 != "Dataset" && $1 !~ /^\x27?\[/ {print; exit}')
      base=$(echo "$row" | cut -d, -f2)
      mean=$(echo "$row" | cut -d, -f3)
      mark=$(echo "$row" | cut -d, -f4 | tr -d "' ")
      [ -z "$mark" ] && mark="-"
      printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$f" "$1" "$2" "$base_lr" "$base_ep" "$tester" \
        "$base" "$mean" "$mark" >> "$tt"
    done
  done
done
rm -rf "$tmp"
mv "$out" golden_experimenter.tsv
mv "$tt" golden_ttests.tsv

# Weka's own example data sets: data/weka/golden_examples.tsv.
bash "$here/make_weka_examples_golden.sh"
