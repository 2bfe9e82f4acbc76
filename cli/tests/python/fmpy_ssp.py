"""Validates every .ssd/.ssv of an SSP package against fmpy's SSP 1.0 schemas (lxml), and
with --simulate runs fmpy's simulate_ssp on its SystemStructure.ssd with the parameter set
it binds (SET: that set's name, checked) and
writes every recorded connector as CSV (repr: round-trip precision).

usage: fmpy_ssp.py PACKAGE.ssp [--simulate SET STOP STEP OUT.csv]
"""
import os
import sys
import time
import zipfile

from lxml import etree
import fmpy
from fmpy.ssp.ssd import read_ssd
from fmpy.ssp.simulation import simulate_ssp
import fmpy.fmi1

# fmpy unloads each FMU's library after fmi2FreeInstance. A pythonfmu FMU embeds Python;
# unloading it inside this (Python) process runs its teardown in the host interpreter and
# now and then corrupts the heap ("corrupted double-linked list"; cppfmu/PythonFMU in a
# Python host, NTNU-IHB/PythonFMU#213 and viproma/cppfmu#3). Every instance is still
# terminated and freed; the libraries stay loaded until the process ends, which skips
# their teardown with os._exit.
fmpy.fmi1._FMU.freeLibrary = lambda self: None

ssp = sys.argv[1]
schema_dir = os.path.join(os.path.dirname(fmpy.__file__), 'ssp', 'schema')
with zipfile.ZipFile(ssp) as z:
    for name in z.namelist():
        if name.endswith('.ssd'):
            xsd = 'SystemStructureDescription.xsd'
        elif name.endswith('.ssv'):
            xsd = 'SystemStructureParameterValues.xsd'
        else:
            continue
        schema = etree.XMLSchema(file=os.path.join(schema_dir, xsd))
        doc = etree.parse(z.open(name))
        if not schema.validate(doc):
            print('INVALID %s: %s' % (name, schema.error_log))
            sys.exit(1)
        print('valid %s' % name)

if len(sys.argv) > 2 and sys.argv[2] == '--simulate':
    set_name, stop, step, out = sys.argv[3], float(sys.argv[4]), float(sys.argv[5]), sys.argv[6]
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    from cosim_ssp import bound_parameter_set
    chosen = bound_parameter_set(read_ssd(ssp))
    assert chosen.name == set_name, 'SystemStructure.ssd binds %s, not %s' % (chosen.name, set_name)
    started = time.time()
    result = simulate_ssp(ssp, stop_time=stop, step_size=step, parameter_set=chosen)
    print('fmpy seconds %.6f' % (time.time() - started))
    with open(out, 'w') as f:
        f.write(','.join(result.dtype.names) + '\n')
        for row in result:
            f.write(','.join(repr(float(v)) for v in row) + '\n')
    sys.stdout.flush()
    os._exit(0)
