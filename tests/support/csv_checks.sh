# Shell helpers for the tests that read a run's CSVs (sourced, not run).

# Succeeds when every number of the CSV file $1 is finite but its `fell` and `upright`
# columns, which must be nan: the world counts no falls.
finite_but_fell() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) { if ($i == "fell") c = i; if ($i == "upright") u = i }; next }
    { for (i = 1; i <= NF; ++i) if (i == c || i == u ? $i != "nan" : tolower($i) ~ /nan|inf/) bad = 1 }
    END { exit !(c > 0 && u > 0 && !bad) }' "$1"
}
