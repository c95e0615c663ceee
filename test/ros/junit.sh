# JUnit results for the shell-script tests of test/ros (sourced): one test case per file.
#   junit_result FILE SUITE CASE passed|failed|skipped [MESSAGE]
junit_result() {
  local file="$1" suite="$2" case="$3" verdict="$4" message="${5:-}" failures=0 skipped=0 body=""
  message=$(printf '%s' "$message" | sed -e 's/&/\&amp;/g' -e 's/</\&lt;/g' -e 's/>/\&gt;/g' -e 's/"/\&quot;/g')
  case "$verdict" in
    failed) failures=1; body="<failure message=\"$message\"/>" ;;
    skipped) skipped=1; body="<skipped message=\"$message\"/>" ;;
  esac
  local status=run
  [ "$verdict" = skipped ] && status=notrun
  mkdir -p "$(dirname "$file")"
  cat > "$file" << XML
<?xml version="1.0" encoding="UTF-8"?>
<testsuites tests="1" failures="$failures" disabled="0" errors="0" name="$suite">
  <testsuite name="$suite" tests="1" failures="$failures" disabled="0" skipped="$skipped" errors="0">
    <testcase name="$case" status="$status" classname="$suite">$body</testcase>
  </testsuite>
</testsuites>
XML
}
