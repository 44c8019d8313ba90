#!/usr/bin/env bash
# Seeds fuzz/corpus/<target>/ from the repository's fixtures (the corpora
# are not committed; findings are kept in fuzz/regressions/<target>/).
set -euo pipefail
cd "$(dirname "$0")"
fx=../fixtures
c=corpus
mkdir -p $c/scene_json $c/scene_yaml $c/ros_map $c/astron_knowledge $c/wdag_knowledge $c/matrix_record $c/hri_knowledge $c/fit_csv $c/end_to_end
cp $fx/scenes/*.json $fx/bad/*.json $c/scene_json/
cp $fx/scenes/*.yaml $fx/bad/*.yaml $c/scene_yaml/
# JSON is YAML too: the JSON scenes seed the YAML target as well
cp $fx/scenes/*.json $c/scene_yaml/
# end to end: the JSON scenes (their files resolve beside fixtures/scenes)
cp $fx/scenes/*.json $c/end_to_end/
for y in $fx/bad/maps/ok.yaml $fx/bad/maps/coarse.yaml $fx/maps/*/*.yaml; do
  n=$(echo "${y#../}" | tr '/' '_')
  { cat "$y"; printf '\0\0'; cat $fx/bad/maps/free-40x20.pgm; } > "$c/ros_map/$n"
done
cp $fx/knowledge/astron.json $fx/bad/knowledge/*.json $c/astron_knowledge/
cp $fx/knowledge/wdag.json $fx/knowledge/handover-fig4.12.json $c/wdag_knowledge/
python3 - "$fx" "$c" <<'PY'
import json, sys, pathlib
fx, c = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
# each record of the matrix file, alone
m = json.loads((fx / "knowledge/handover-fig4.12.json").read_text())
records = m.get("actions", m.get("records", [m]))
for i, r in enumerate(records if isinstance(records, list) else [records]):
    (c / "matrix_record" / f"record{i}.json").write_text(json.dumps(r))
# the inline knowledge and hri blocks of the scenes
for p in sorted((fx / "scenes").glob("*.json")):
    s = json.loads(p.read_text())
    if isinstance(s.get("knowledge"), dict):
        (c / "astron_knowledge" / p.name).write_text(json.dumps(s["knowledge"]))
    h = s.get("hri", {}).get("knowledge")
    if isinstance(h, dict):
        (c / "hri_knowledge" / p.name).write_text(json.dumps(h))
PY
cp $fx/knowledge/hri*.json $c/hri_knowledge/
printf 'd,phi_deg,reliability\n0.5,0,0.4\n1.1,30,0.46\n2.0,90,0.2\n' > $c/fit_csv/header.csv
printf '0.5,0,0.4\n1,0,0.5\n' > $c/fit_csv/plain.csv
printf 'd,phi_deg,reliability\n0.5,nan,0.4\n1e308,0,2\n' > $c/fit_csv/odd.csv
for d in $c/*; do echo "$d: $(ls "$d" | wc -l) seeds"; done
