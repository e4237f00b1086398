#!/usr/bin/env bash
# Regenerates data/weka/golden.tsv: Weka 3.6's own cross-validation figures for the fixture
# data sets (needs the Debian package weka). Columns: file, L, N, percent correct, MAE, RAE,
# weighted F, weighted AUC, exactly as Weka prints them.
set -euo pipefail
cd "$(dirname "$0")/../data/weka"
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
