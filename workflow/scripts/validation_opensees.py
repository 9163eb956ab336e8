"""Adapter of rule validation_opensees: elastokin against OpenSeesPy at fixed poses."""

from elastokin.io.log import logged
from elastokin.io.netcdf import write_dataset
from elastokin.validation import crosscheck
from elastokin.validation.opensees_model import import_opensees

smk = snakemake  # noqa: F821 (injected by Snakemake)

with logged(smk.log[0]):
    try:
        import_opensees()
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
