"""Adapter of rule validation_opensees: elastokin against OpenSeesPy at fixed poses."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))  # the repository (validation/)

from elastokin.dataset import write_dataset
from elastokin.study import logged
from validation import crosscheck

smk = snakemake  # noqa: F821 (injected by Snakemake)

with logged(smk.log[0]):
    try:
        crosscheck.vm.import_opensees()
    except ImportError as exc:
        raise SystemExit(f"validation_opensees: OpenSeesPy is needed for the cross-check "
                         f"(pip install 'openseespy>=3.7.1'): {exc}") from None
    opensees = {**crosscheck.DEFAULTS["opensees"], **smk.params.opensees}
    ds = crosscheck.opensees_crosscheck(smk.params.settings, poses=opensees["poses"],
                                        radii=opensees["radii"])
    write_dataset(ds, smk.output[0])
    verdicts = list(ds["verdict"].values)
    print(f"{verdicts.count('pass')} of {len(verdicts)} comparisons pass (OpenSees "
          f"{ds.attrs['opensees_version']})")
