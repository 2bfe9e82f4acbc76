"""Runs one system description of an SSP package in fmpy's simulate_ssp or in libcosim
(libcosimpy) and prints, as `key value` lines, the patient each master applied (read back
from the components after initialization) and the final MISE and J of PatientGait.

usage: cosim_ssp.py fmpy PACKAGE.ssp STOP STEP
       cosim_ssp.py libcosim PACKAGE.ssp STOP STEP

Both read only SystemStructure.ssd: fmpy's read_ssd opens that entry by name (and
simulate_ssp applies no binding by itself: the caller passes a parameter set, here the one
SystemStructure.ssd binds); libcosim's SSP loader reads <folder>/SystemStructure.ssd (its
set_ssd_file_name is not in libcosimc's C API, so libcosimpy cannot pick a variant; given
the path of a variant .ssd it still runs SystemStructure.ssd). A variant is run from the
package of that patient, KafoSystem-<patient>.ssp.
"""
import os
import sys
import zipfile

# What every master reports: (component, variable).
READ_BACK = [('Controller', 'controller.kp'), ('Controller', 'controller.ki'),
             ('Motor', 'knee.angle_start')] + \
            [('Patient', 'patient.weakness[%d]' % j) for j in range(1, 9)] + \
            [('Patient', 'cost.beta'), ('Patient', 'patient.body_mass')]
METRICS = [('Patient', 'metrics.mise'), ('Patient', 'metrics.cost')]


def report(values):
    for (c, v), x in values.items():
        print('%s.%s %r' % (c, v, float(x)))
    sys.stdout.flush()


def bound_parameter_set(ssd):
    """The parameter values SystemStructure.ssd binds (to the system, or to components with
    bare names), as one set with `<Component>.<variable>` names: what simulate_ssp takes."""
    from types import SimpleNamespace
    params, names = [], []
    for b in ssd.system.parameterBindings:
        for s in b.parameterValues:
            names.append(s.name)
            params += s.parameters
    for e in ssd.system.elements:
        for b in getattr(e, 'parameterBindings', []):
            for s in b.parameterValues:
                names.append(s.name)
                params += [SimpleNamespace(name='%s.%s' % (e.name, p.name), value=p.value)
                           for p in s.parameters]
    return SimpleNamespace(name=','.join(sorted(set(names))), parameters=params)


def run_fmpy(ssp, stop, step):
    import fmpy.fmi1
    from fmpy.ssp import simulation
    from fmpy.ssp.ssd import read_ssd
    # See fmpy_ssp.py: the FMU libraries stay loaded until os._exit.
    fmpy.fmi1._FMU.freeLibrary = lambda self: None
    ssd = read_ssd(ssp)
    chosen = bound_parameter_set(ssd)
    print('ssd %s' % ssd.name)
    print('parameter_set %s' % chosen.name)
    values = {}
    original_instantiate, original_free = simulation.instantiate_fmu, simulation.free_fmu

    def instantiate(component, *args, **kwargs):
        original_instantiate(component, *args, **kwargs)
        for c, v in READ_BACK:
            if c == component.name:
                values[(c, v)] = simulation.get_value(component, v)

    def free(component):
        for c, v in METRICS:
            if c == component.name:
                values[(c, v)] = simulation.get_value(component, v)
        original_free(component)

    simulation.instantiate_fmu, simulation.free_fmu = instantiate, free
    simulation.simulate_ssp(ssp, stop_time=stop, step_size=step, parameter_set=chosen)
    report(values)


def run_libcosim(ssp, stop, step):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimEnums import CosimVariableType
    ns = lambda t: int(round(t * 1e9))
    with zipfile.ZipFile(ssp) as z:
        names = [n for n in z.namelist() if '/' not in n and n.endswith('.ssd')]
    print('root ssd files %s' % ' '.join(names))
    ex = CosimExecution.from_ssp_file(ssp, step_size=ns(step))
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    refs = {}
    for info in ex.slave_infos():
        name = info.name.decode()
        idx = ex.slave_index_from_instance_name(name)
        for var in ex.slave_variables(idx):
            refs[(name, var.name.decode())] = (idx, var.reference)

    def read(keys):
        return {k: obs.last_real_values(refs[k][0], [refs[k][1]])[0] for k in keys}

    # One step: libcosim has initialized the components (and applied the variant's
    # parameter set) before it; parameters do not change in a step.
    assert ex.step(1)
    values = read(READ_BACK)
    assert ex.simulate_until(ns(stop)), 'libcosim stopped before %g s' % stop
    values.update(read(METRICS))
    report(values)


if __name__ == '__main__':
    if sys.argv[1] == 'fmpy':
        run_fmpy(sys.argv[2], float(sys.argv[3]), float(sys.argv[4]))
    else:
        run_libcosim(sys.argv[2], float(sys.argv[3]), float(sys.argv[4]))
    os._exit(0)
