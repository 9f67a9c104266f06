# Sourced by the scripts: paths and environment shared by setup, build and test.
ME_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
ME_WS="${ME_WS:-$ME_ROOT/.ws}"
# ROS tools need Debian's python3, not a pyenv or venv one.
export PATH="/usr/bin:/bin:/usr/sbin:/sbin:$PATH"
export PYTHONNOUSERSITE=1
unset PYTHONPATH PYTHONHOME VIRTUAL_ENV PYENV_VERSION
export ROS_HOME="${ROS_HOME:-$ME_WS/ros_home}"
export ROS_LOG_DIR="${ROS_LOG_DIR:-$ROS_HOME/log}"
me_jobs() { local n; n=$(nproc 2>/dev/null || echo 2); echo "${ME_JOBS:-$n}"; }
