#!/usr/bin/env bash
# `nginx -t` on deploy/nginx/nginx.conf outside a container: the compose service names are
# replaced by 127.0.0.1 (nginx resolves upstreams while checking) and /tmp paths by a scratch
# directory; everything else is checked as written.
#
#   nginx_config_test.sh NGINX_CONF WORK_DIR
set -euo pipefail
conf="$1" work="$2"
nginx="$(command -v nginx || echo /usr/sbin/nginx)"
[ -x "$nginx" ] || { echo "nginx_config_test: nginx missing: run deploy/install-deps.sh" >&2; exit 2; }
rm -rf "$work" && mkdir -p "$work"
sed -e 's/server server-[a-z]*:/server 127.0.0.1:/' -e "s#/tmp/#$work/#g" "$conf" >"$work/nginx.conf"
"$nginx" -t -e stderr -p "$work" -c "$work/nginx.conf"
