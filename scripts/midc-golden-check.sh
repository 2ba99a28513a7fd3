#!/usr/bin/env bash
# Issue 16 item 5: gensky's clear-sky sun and gendaylit's sun (driven by the measured DNI and
# DHI) against NREL MIDC's Golden series of 2018-10-18 (fixtures/measured), through Perez et
# al. (1990) luminous efficacy, by solar altitude. Prints the table.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo test --release -p gendaylit-rs --test midc_golden -- --nocapture 2>&1 | sed -n '/^MIDC SRRL/,/^$/p'
