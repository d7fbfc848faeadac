#!/usr/bin/env bash
# The repository stands on its own: its text cites only files inside it.
# Fails, listing file:line, on
#   - citations of the project's private notes (the spec, the design and
#     style notes, the folder they live in) and of granpack's issue numbers;
#   - the paper's equations, figures or sections cited by LaTeX label
#     ("Eq. newft") instead of the printed number (docs/equations.md);
#   - a cited docs/*.md that does not exist, or a cited section
#     (docs/x.md "Title", README.md "Title") that is not a heading there.
# Peers' issues and PRs (LAMMPS, ESPResSo, ...) are fine.
# Usage: check_citations.sh [repository root]
set -u
root=${1:-$(cd "$(dirname "$0")/.." && pwd)}
cd "$root" || exit 2

scan=(src tests python docs scripts bench fuzz cmake README.md ARCHITECTURE.md CMakeLists.txt Makefile)
self=tests/check_citations.sh

files=()
while IFS= read -r f; do
  [[ $f == "$self" ]] && continue
  files+=("$f")
done < <(find "${scan[@]}" -type f \( -name '*.h' -o -name '*.cpp' -o -name '*.py' -o -name '*.md' \
  -o -name '*.sh' -o -name '*.txt' -o -name '*.cmake' -o -name 'Makefile' -o -path 'bench/peers/*' \) \
  2>/dev/null | sort)

failures=0
report() {  # report WHAT < grep -n output (file:line:text)
  local what=$1 line
  while IFS= read -r line; do
    echo "FAIL ($what): $line"
    failures=$((failures + 1))
  done
}

# Split so that this file does not match its own patterns.
S='SP''EC'; D='DESIGN''\.md'; T='STYLE''\.md'; H='shar''ed/'
report "private notes" < <(grep -n -E "\\b$S\\b|$D|$T|$H" "${files[@]}")

# granpack's own issue numbers; lines naming a peer are left alone.
peers='LAMMPS|ESPResSo|YADE|HOOMD|OpenMM|MercuryDPM|jax-md|LIGGGHTS|libhdf5|HDF5|CHOLMOD|Eigen|GSL|CLI11|github\.com'
report "issue number" < <(grep -n -E "\\b[Ii]ssues? #?[0-9]+|\\bthe [Ii]ssue's\\b|\\b[Dd]eliverables? [0-9]" \
  "${files[@]}" | grep -v -E "$peers")

# The paper's LaTeX labels after Eq./Fig./Sec. (docs/equations.md maps them;
# that page names them on purpose).
eq='vp|vs|fn|ft|Ft|energy|stress-strain|R|affine|emt_k|emt_mu2?|kovermu|nu_e|const|fred2?|mu1|k1|RFDF|RFDM'
eq+='|stress2?|Z|phi-p|NPST|NBT|UCT|scaling|gap|p_gap|K_gap|newft|Kema|mema|Fema|km_i|inclusion|old|new'
eq+='|new_scaling2?|D1|D6|D7|dissip|z2d|phi2d'
fig='setup|velocities_linear|coord|exp|mu_1/3|kovermu(_fig)?|alpha|nonaffine|gamma|zeta|chains|theory'
sec='intro|back|background-forces|viscoelastic|md|experiments|numerics|sectheory|summary|sc-ema|theory|nonaffine'
labels=()
for f in "${files[@]}"; do [[ $f == docs/equations.md ]] || labels+=("$f"); done
label_re="\\bEqs?\\. \\(?($eq)([^A-Za-z0-9_(]|$)|\\bFigs?\\. ($fig)([^A-Za-z0-9_]|$)"
label_re+="|\\bSec\\. \"?($sec)\"?([^A-Za-z0-9_-]|$)"
report "LaTeX label, cite the printed number" < <(grep -n -E "$label_re" "${labels[@]}")

# Cited docs exist (docs/x.md anywhere, [text](x.md) links inside docs/);
# cited sections are headings (or bold phrases) of the cited file.
link='^(docs/[^:]+:[0-9]+):\]\(([^)#]+)$'
section='^([^:]+:[0-9]+):([^ ]+) "(.*)"$'
while IFS= read -r hit; do
  [[ $hit =~ ^([^:]+:[0-9]+):(.*)$ ]] || continue
  [[ -f ${BASH_REMATCH[2]} ]] || report "missing file" <<<"$hit"
done < <(grep -n -o -E 'docs/[A-Za-z0-9_.-]+\.md' "${files[@]}")
while IFS= read -r hit; do
  [[ $hit =~ $link ]] || continue
  [[ -f docs/${BASH_REMATCH[2]} ]] || report "missing file" <<<"$hit"
done < <(grep -n -o -E '\]\([A-Za-z0-9_.-]+\.md' docs/*.md)
while IFS= read -r hit; do
  [[ $hit =~ $section ]] || continue
  doc=${BASH_REMATCH[2]} title=${BASH_REMATCH[3]}
  [[ -f $doc ]] || continue
  grep -E '^#+ |\*\*' "$doc" | grep -q -i -F -- "$title" || report "missing section" <<<"$hit"
done < <(grep -n -o -E '(docs/[A-Za-z0-9_.-]+\.md|README\.md|ARCHITECTURE\.md) "[^"]+"' "${files[@]}")

if ((failures > 0)); then
  echo "$failures citation(s) point outside the repository or to nothing (see above)"
  exit 1
fi
echo "citations: all inside the repository (${#files[@]} files)"
