# shellcheck shell=bash
# Sourced by scripts/sanitize.sh and scripts/sanitize-tsan-parts.sh: the sanitizers write every
# report (the tests' and their children's) into one folder through their log_path, so that a
# child's report is seen whatever its test expects of its exit code.
#
#   sanitizer_reports_reset DIR             empties DIR (made if missing) before a run
#   sanitizer_reports_status DIR NAME RC    prints every report in DIR to stderr (NAME: the
#                                           calling script) and echoes the run's status: 1 if any
#                                           report is there, else RC

sanitizer_reports_reset() {
  rm -rf "$1"
  mkdir -p "$1"
}

sanitizer_reports_status() {
  local reports="$1" name="$2" status="$3" report
  if compgen -G "$reports/*" >/dev/null; then
    for report in "$reports"/*; do
      echo "$name: report $report:" >&2
      cat "$report" >&2
    done
    status=1
  fi
  echo "$status"
}
