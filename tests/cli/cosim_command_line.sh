#!/usr/bin/env bash
# The launcher's command line as a new user meets it: --help at once (under
# a second, no bootstrap or build first), `scenes` listing every shipped scene
# with its description, a mistyped scene refused with the closest name, a
# shipped scene run by name, progress lines within 80 columns (to a pipe and
# on a terminal), and the results line naming every output written.
set -u
source "$(dirname "$0")/cosim_common.bash"

# --help without COSIM_APP: the path a user takes, which bootstraps and
# builds before anything else (seconds) unless help comes first.
started=$(date +%s%N)
help="$(env -u COSIM_APP "$launcher" --help 2>"$work/help.err")"
code=$?
milliseconds=$((($(date +%s%N) - started) / 1000000))
if [ "$code" -eq 0 ] && grep -q "^usage:" <<<"$help" && grep -q "scripts/cosim scenes" <<<"$help" &&
  [ "$milliseconds" -lt 1000 ] && [ ! -s "$work/help.err" ]; then
  pass "--help in $milliseconds ms"
else
  fail "--help: exit $code in $milliseconds ms, stderr: $(head -3 "$work/help.err")"
fi
env -u COSIM_APP "$launcher" run --help >/dev/null 2>&1 || fail "run --help: exit $?"

# scenes: each shipped scene once, with its description, within 80 columns.
listing="$(env -u COSIM_APP COLUMNS=80 "$launcher" scenes 2>&1)" || fail "scenes: exit $?"
missing=0
while IFS= read -r file; do
  name="${file#"$root/scenes/"}"
  name="${name%.pbtxt}"
  description="$(sed -n 's/^description: *"\(.*\)" *$/\1/p' "$file" | head -c 20)"
  grep -qE "^  $name +${description:0:10}" <<<"$listing" || {
    fail "scenes does not list $name with its description"
    missing=1
  }
done < <(find "$root/scenes" -name '*.pbtxt')
wide="$(awk 'length > 80' <<<"$listing")"
[ -z "$wide" ] || fail "scenes lines wider than 80 columns: $wide"
[ "$missing" -eq 1 ] || [ -n "$wide" ] || pass "scenes lists $(($(wc -l <<<"$listing") - 1)) scenes"

# A mistyped scene: exit 2, the closest shipped scene named, nothing written.
for typo in dam_brek scenes/spl9.pbtxt collapse/spl07_a5; do
  case "$typo" in
    dam_brek) expected=scenes/dam_break.pbtxt ;;
    scenes/spl9.pbtxt) expected=scenes/collapse/spl09.pbtxt ;;
    *) expected="scenes/collapse/spl07_a4.pbtxt or scenes/collapse/spl07_a1.pbtxt" ;;
  esac
  code=0
  (cd "$work" && "$launcher" run "$typo" --out "$work/typo" >/dev/null 2>"$work/typo.err") || code=$?
  if [ "$code" -eq 2 ] && grep -q "$typo: scene file not found; did you mean" "$work/typo.err" &&
    grep -q "${expected%% *}" "$work/typo.err" && [ ! -e "$work/typo" ]; then
    pass "$typo: $(cat "$work/typo.err")"
  else
    fail "$typo: exit $code, $(cat "$work/typo.err")"
  fi
done
(cd "$work" && "$launcher" check dam_break >"$work/by_name.txt" 2>&1) &&
  grep -q "scene is valid" "$work/by_name.txt" && pass "check dam_break: a shipped scene by name" ||
  fail "check dam_break: $(tail -2 "$work/by_name.txt")"

# Progress to a pipe (a line every 10 %) and on a terminal (redrawn with \r),
# every line within 80 columns; then the results line.
out="$work/progress"
"$launcher" run "$scene" "${short_run[@]}" --in-process --out "$out" >"$work/stdout" \
  2>"$work/stderr" || fail "progress run: exit $?: $(tail -3 "$work/stderr")"
lines=$(grep -c '%' "$work/stderr")
wide="$(grep '%' "$work/stderr" | awk 'length > 80')"
if [ "$lines" -ge 5 ] && [ -z "$wide" ]; then
  pass "$lines progress lines to a pipe, none over 80 columns"
else
  fail "progress to a pipe: $lines lines, too wide: $(head -c 300 <<<"$wide")"
fi
if command -v script >/dev/null; then
  COLUMNS=80 script -qec "'$launcher' run '$scene' ${short_run[*]} --set run.end.T=0.6 \
    --in-process --out '$work/tty'" /dev/null >"$work/tty.txt" 2>&1 </dev/null || true
  redraws=$(tr '\r' '\n' <"$work/tty.txt" | grep -c '%')
  wide="$(tr '\r' '\n' <"$work/tty.txt" | sed 's/\x1b\[K//g' | grep '%' | awk 'length > 79')"
  if [ "$redraws" -ge 1 ] && [ -z "$wide" ]; then
    pass "$redraws progress redraws on a terminal, none over 79 columns"
  else
    fail "progress on a terminal: $redraws redraws, too wide: $(head -c 300 <<<"$wide")"
  fi
fi
results="$(grep '^results: ' "$work/stdout")"
all_listed=1
for item in summary.json probes.csv scene.pbtxt fluid.pvd "fields/ (" "profiles/ (3 files)" \
  "snapshots/ (4 files)"; do
  grep -qF "$item" <<<"$results" || { fail "results line lacks $item: $results"; all_listed=0; }
done
[ "$all_listed" -eq 0 ] || pass "$results"

# check --fluid-ranks N: the fluid's slabs for N ranks, sized by the initial
# liquid (the dam break's column holds all of it: the slabs share its
# columns, the last takes the dry tank); refused values exit 2 alone.
(cd "$work" && "$launcher" check dam_break --fluid-ranks 3 >"$work/ranks.txt" 2>&1)
code=$?
if [ "$code" -eq 0 ] && [ "$(grep -c '^  rank [0-2]: columns' "$work/ranks.txt")" -eq 3 ] &&
  grep -q '^  rank 0: columns \[0, 20) (20), .* 1200 liquid' "$work/ranks.txt" &&
  grep -q '^halo per step: [1-9][0-9]* bytes in 8 messages' "$work/ranks.txt" &&
  grep -q "scene is valid" "$work/ranks.txt"; then
  pass "check dam_break --fluid-ranks 3: $(grep -c 'rank' "$work/ranks.txt") slab lines"
else
  fail "check --fluid-ranks 3: exit $code, $(head -c 600 "$work/ranks.txt")"
fi
for bad in "check dam_break --fluid-ranks 0" "check dam_break --fluid-ranks 2x" \
  "check dam_break --fluid-ranks 5000" "run dam_break --fluid-ranks 2"; do
  code=0
  # shellcheck disable=SC2086
  (cd "$work" && "$launcher" $bad --out "$work/ranks_run" >"$work/bad_ranks.out" 2>"$work/bad_ranks.err") || code=$?
  if [ "$code" -eq 2 ] && grep -q "fluid-ranks" "$work/bad_ranks.err" && [ ! -s "$work/bad_ranks.out" ] &&
    [ ! -e "$work/ranks_run" ]; then
    pass "$bad: $(head -1 "$work/bad_ranks.err")"
  else
    fail "$bad: exit $code, $(head -c 300 "$work/bad_ranks.err") $(head -c 300 "$work/bad_ranks.out")"
  fi
done
finish_test
