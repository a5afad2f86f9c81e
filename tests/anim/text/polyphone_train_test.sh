#!/bin/sh
# mien_polyphone_train on a small file in the CPP format (docs/text.md): the held-out lines
# (index % 10 == 9) choose nothing (other labels and sentences there leave the weights file
# byte for byte the same), the out-of-fold readings (--cv-readings) list every train line once
# and no held-out line, and the file reads the train sentences' readings.
#   polyphone_train_test.sh TRAINER WORK_DIR
set -eu
trainer=$1
work=$2
rm -rf "$work"
mkdir -p "$work"
cd "$work"

# Twenty lines: 行 (hang2 in 银行 and 行业, xing2 in 行走 and 步行) and 长 (zhang3 in 校长,
# chang2 in 很长); lines 9 and 19 are the held-out ones.
write_data() {  # $1: the held-out lines' sentence, $2: their label
  : > dev.sent
  : > dev.lb
  i=0
  while [ $i -lt 20 ]; do
    if [ $((i % 10)) -eq 9 ]; then
      printf '%s\n' "$1" >> dev.sent
      printf '%s\n' "$2" >> dev.lb
    else
      case $((i % 4)) in
        0) printf '他在银▁行▁工作了%d年。\n' $i >> dev.sent; echo hang2 >> dev.lb ;;
        1) printf '我们每天一起▁行▁走%d里。\n' $i >> dev.sent; echo xing2 >> dev.lb ;;
        2) printf '这所学校的校▁长▁姓王，第%d任。\n' $i >> dev.sent; echo zhang3 >> dev.lb ;;
        3) printf '那条路很▁长▁，走了%d天。\n' $i >> dev.sent; echo chang2 >> dev.lb ;;
      esac
    fi
    i=$((i + 1))
  done
}

write_data '他在银▁行▁工作。' hang2
"$trainer" dev.sent dev.lb weights.tsv --cv-readings out_of_fold.tsv 2> train.log
write_data '她的头发很▁长▁，一直步行到河边。' zhang3
"$trainer" dev.sent dev.lb other.tsv 2> other.log
cmp weights.tsv other.tsv || { echo "the held-out lines changed the weights"; exit 1; }

# One out-of-fold row per train line (18), each line once, none of them held out.
rows=$(wc -l < out_of_fold.tsv)
[ "$rows" -eq 18 ] || { echo "expected 18 out-of-fold rows, got $rows"; exit 1; }
cut -f1 out_of_fold.tsv | sort -n | uniq -d | grep . && { echo "a line read twice"; exit 1; }
cut -f1 out_of_fold.tsv | awk '$1 % 10 == 9 { bad = 1 } END { exit bad }' || { echo "a held-out line in the cross-validation"; exit 1; }
awk -F'\t' 'NF < 6 || $2 != "行" && $2 != "长" { bad = 1 } END { exit bad }' out_of_fold.tsv ||
  { echo "malformed out-of-fold row"; exit 1; }

# Both characters are in the file, with a bias row for each reading of their train sentences.
for row in '行	*	hang2' '行	*	xing2' '长	*	zhang3' '长	*	chang2'; do
  grep -qF "$row	" weights.tsv || { echo "no row '$row' in the weights"; exit 1; }
done
echo ok
