# Shared start of the experiment scripts (sourced, not run): options, checks, MPI as root.
#
#   source "$(dirname "$0")/lib/script.sh"      # (or ../lib/script.sh from benchmarks/)
#   ranks=$(nproc) out=runs/x build=build/release    # defaults first
#   parse_options NAME ranks out build quick! -- "$@"
#   need_binary "$build/spsarl"
#   positive --ranks "$ranks"
#   allow_mpi_as_root
#
# parse_options: each NAME after the script's name is an option --NAME (dashes in options are
# underscores in names) whose value is stored in the variable NAME; NAME! is a flag set to 1.
# -h/--help prints the script's header comment; an unknown option or a missing value exits 2.

script_name=${script_name:-$(basename "$0" .sh)}

die_usage() { echo "$script_name: $* (see --help)" >&2; exit 2; }

print_help() {  # the header comment, from line 2 to the first line that is not a comment
  awk 'NR > 1 && !/^#/ { exit } NR > 1 { sub(/^# ?/, ""); print }' "$0"
}

parse_options() {
  script_name=$1
  shift
  local -a names=()
  while [ $# -gt 0 ] && [ "$1" != -- ]; do names+=("$1"); shift; done
  [ $# -gt 0 ] && shift  # the --
  while [ $# -gt 0 ]; do
    case $1 in -h | --help) print_help; exit 0 ;; esac
    local found=0 n var
    for n in "${names[@]}"; do
      var=${n%!}
      [ "$1" = "--${var//_/-}" ] || continue
      found=1
      if [ "$n" != "$var" ]; then
        printf -v "$var" '%s' 1
        shift
      else
        [ $# -ge 2 ] || die_usage "$1 needs a value"
        printf -v "$var" '%s' "$2"
        shift 2
      fi
      break
    done
    [ "$found" = 1 ] || die_usage "unknown option $1"
  done
}

need_binary() {  # need_binary PATH: a built program, or a message that says how to build it
  [ -x "$1" ] || {
    echo "$script_name: $1 not found; build first: cmake --preset release && cmake --build --preset release" >&2
    exit 1
  }
}

positive() {  # positive OPTION VALUE
  [[ $2 =~ ^[1-9][0-9]*$ ]] || die_usage "$1 must be a positive integer, got '$2'"
}

# OpenMPI refuses to run as root unless told; CI and these machines run as root.
allow_mpi_as_root() {
  if [ "$(id -u)" -eq 0 ]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
}
