#!/usr/bin/python3
"""Writes the fuzz seed corpus: small valid files of each format, a few real headers from
../shared/data (cut short), and hand-mutated variants (wrong sizes, huge sizes, bad types,
truncation). Run with Debian's /usr/bin/python3 (numpy, tifffile). Re-running replaces the files."""
import bz2, gzip, os, struct, zlib, base64, sys
import numpy as np
import tifffile

here = os.path.dirname(os.path.abspath(__file__))
shared = os.path.join(here, '..', '..', '..', 'shared', 'data')

def put(target, name, data):
    os.makedirs(os.path.join(here, target), exist_ok=True)
    with open(os.path.join(here, target, name), 'wb') as f:
        f.write(data if isinstance(data, bytes) else data.encode())

ramp = (np.arange(4 * 3 * 2) * 7 % 251).astype(np.uint16)

# NRRD
h = 'NRRD0004\ntype: ushort\ndimension: 3\nsizes: 4 3 2\nendian: little\nspacings: 1 2 3\n'
put('fuzz_nrrd_header', 'raw.nrrd', (h + 'encoding: raw\n\n').encode() + ramp.tobytes())
put('fuzz_nrrd_header', 'gzip.nrrd', (h + 'encoding: gzip\n\n').encode() + gzip.compress(ramp.tobytes()))
put('fuzz_nrrd_header', 'bzip2.nrrd', (h + 'encoding: bzip2\n\n').encode() + bz2.compress(ramp.tobytes()))
put('fuzz_nrrd_header', 'ascii.nrrd', h + 'encoding: ascii\n\n' + ' '.join(map(str, ramp)) + '\n')
put('fuzz_nrrd_header', 'hex.nrrd', h + 'encoding: hex\n\n' + ramp.byteswap().tobytes().hex() + '\n')
put('fuzz_nrrd_header', 'vector.nrrd', 'NRRD0005\ntype: float\ndimension: 4\nsizes: 2 4 3 1\nspace: RAS\n'
    'space directions: none (1,0,0) (0,2,0) (0,0,3)\nspace origin: (1,2,3)\nkinds: vector domain domain domain\n'
    'endian: big\nencoding: raw\n\n' + '\0' * 96)
put('fuzz_nrrd_header', 'skips.nrrd', h + 'encoding: raw\nline skip: 1\nbyte skip: 2\n\nline\nxx' + '\1' * 48)
put('fuzz_nrrd_header', 'byteskip-1.nrrd', (h + 'encoding: raw\nbyte skip: -1\n\n').encode() + b'junk' + ramp.tobytes())
put('fuzz_nrrd_header', 'mut-huge.nrrd', 'NRRD0004\ntype: float\ndimension: 3\nsizes: 100000 100000 100000\nencoding: gzip\n\n\x1f\x8b')
put('fuzz_nrrd_header', 'mut-overflow.nrrd', 'NRRD0004\ntype: double\ndimension: 3\nsizes: 4294967296 4294967296 4294967296\nencoding: raw\n\n')
put('fuzz_nrrd_header', 'mut-truncated.nrrd', (h + 'encoding: raw\n\n').encode() + ramp.tobytes()[:11])
put('fuzz_nrrd_header', 'mut-type.nrrd', h.replace('ushort', 'block') + 'encoding: raw\n\n')
put('fuzz_nrrd_header', 'mut-pattern.nrrd', h + 'encoding: raw\ndata file: s%d%s 1 1000000000 1\n')
quarter = os.path.join(shared, 'vtk-headsq-quarter', 'quarter.nhdr')
if os.path.exists(quarter):
    put('fuzz_nrrd_header', 'real-quarter.nhdr', open(quarter, 'rb').read())

# MetaImage
m = 'ObjectType = Image\nNDims = 3\nDimSize = 4 3 2\nElementSpacing = 1 2 3\nOffset = 1 2 3\nTransformMatrix = 1 0 0 0 1 0 0 0 1\nElementType = MET_USHORT\n'
put('fuzz_metaimage_header', 'raw.mha', (m + 'ElementDataFile = LOCAL\n').encode() + ramp.tobytes())
z = zlib.compress(ramp.tobytes())
put('fuzz_metaimage_header', 'zlib.mha', (m + f'CompressedData = True\nCompressedDataSize = {len(z)}\nElementDataFile = LOCAL\n').encode() + z)
put('fuzz_metaimage_header', 'channels.mha', (m.replace('MET_USHORT', 'MET_UCHAR') + 'ElementNumberOfChannels = 2\nElementDataFile = LOCAL\n').encode() + bytes(48))
put('fuzz_metaimage_header', 'mut-dims.mha', m.replace('4 3 2', '4 3') + 'ElementDataFile = LOCAL\n')
put('fuzz_metaimage_header', 'mut-huge.mha', m.replace('4 3 2', '99999 99999 99999') + 'CompressedData = True\nElementDataFile = LOCAL\nx\x9c')
put('fuzz_metaimage_header', 'mut-type.mha', m.replace('MET_USHORT', 'MET_STRING') + 'ElementDataFile = LOCAL\n')
headmr = os.path.join(shared, 'vtk-headmr', 'HeadMRVolume.mhd')
if os.path.exists(headmr):
    put('fuzz_metaimage_header', 'real-headmr.mhd', open(headmr, 'rb').read())

# NIfTI
def nifti1(datatype, bitpix, data, slope=1.0, big=False):
    e = '>' if big else '<'
    hdr = bytearray(352)
    struct.pack_into(e + 'i', hdr, 0, 348)
    struct.pack_into(e + '8h', hdr, 40, 3, 4, 3, 2, 1, 1, 1, 1)
    struct.pack_into(e + 'hh', hdr, 70, datatype, bitpix)
    struct.pack_into(e + '8f', hdr, 76, 1, 1, 2, 3, 1, 1, 1, 1)
    struct.pack_into(e + 'fff', hdr, 108, 352, slope, 0)
    hdr[123] = 2
    struct.pack_into(e + 'hh', hdr, 252, 1, 1)
    struct.pack_into(e + '12f', hdr, 280, 1, 0, 0, 0, 0, 2, 0, 0, 0, 0, 3, 0)
    hdr[344:348] = b'n+1\0'
    return bytes(hdr) + data
put('fuzz_nifti_header', 'u16.nii', nifti1(512, 16, ramp.tobytes()))
put('fuzz_nifti_header', 'be-i16.nii', nifti1(4, 16, ramp.astype('>i2').tobytes(), 2.0, True))
put('fuzz_nifti_header', 'u16.nii.gz', gzip.compress(nifti1(512, 16, ramp.tobytes())))
n2 = bytearray(544)
struct.pack_into('<i8s', n2, 0, 540, b'n+2\0\r\n\x1a\n')
struct.pack_into('<hh', n2, 12, 2, 8)
struct.pack_into('<8q', n2, 16, 3, 4, 3, 2, 1, 1, 1, 1)
struct.pack_into('<8d', n2, 104, 1, 1, 1, 1, 1, 1, 1, 1)
struct.pack_into('<qd', n2, 168, 544, 1.0)
put('fuzz_nifti_header', 'nifti2.nii', bytes(n2) + bytes(24))
put('fuzz_nifti_header', 'mut-truncated.nii', nifti1(512, 16, ramp.tobytes())[:360])
put('fuzz_nifti_header', 'mut-dims.nii', nifti1(512, 16, b'').replace(struct.pack('<8h', 3, 4, 3, 2, 1, 1, 1, 1), struct.pack('<8h', 7, 32767, 32767, 32767, 32767, 32767, 32767, 32767)))
put('fuzz_nifti_header', 'mut-type.nii', nifti1(1536, 128, ramp.tobytes()))
engine = os.path.join(shared, 'ct-engine', 'engine.nii.gz')
if os.path.exists(engine):
    put('fuzz_nifti_header', 'real-engine-head.nii', gzip.open(engine).read(2000))

# Legacy VTK
v = '# vtk DataFile Version 3.0\nseed\n{mode}\nDATASET STRUCTURED_POINTS\nDIMENSIONS 4 3 2\nSPACING 1 2 3\nORIGIN 0 0 0\nPOINT_DATA 24\nSCALARS s unsigned_short 1\nLOOKUP_TABLE default\n'
put('fuzz_vtk_header', 'ascii.vtk', v.format(mode='ASCII') + ' '.join(map(str, ramp)) + '\n')
put('fuzz_vtk_header', 'binary.vtk', v.format(mode='BINARY').encode() + ramp.astype('>u2').tobytes())
put('fuzz_vtk_header', 'vectors.vtk', v.format(mode='BINARY').replace('SCALARS s unsigned_short 1\nLOOKUP_TABLE default', 'VECTORS v float').encode() + bytes(24 * 12))
put('fuzz_vtk_header', 'mut-count.vtk', v.format(mode='ASCII').replace('POINT_DATA 24', 'POINT_DATA 25') + '1 2 3\n')
put('fuzz_vtk_header', 'mut-huge.vtk', v.format(mode='ASCII').replace('4 3 2', '100000 100000 100000').replace('POINT_DATA 24', 'POINT_DATA 1000000000000000') + '1\n')
iron = os.path.join(shared, 'vtk-ironprot', 'ironProt.vtk')
if os.path.exists(iron):
    put('fuzz_vtk_header', 'real-ironprot-head.vtk', open(iron, 'rb').read(400))

# VTI
def vti(attrs, array, appended=b''):
    head = ('<?xml version="1.0"?>\n<VTKFile type="ImageData" version="1.0" byte_order="LittleEndian" ' + attrs + '>\n'
            '<ImageData WholeExtent="0 3 0 2 0 1" Origin="0 0 0" Spacing="1 1 1">\n<Piece Extent="0 3 0 2 0 1">\n'
            '<PointData Scalars="s">' + array + '</PointData>\n</Piece>\n</ImageData>\n')
    if appended:
        return head.encode() + b'<AppendedData encoding="raw">_' + appended + b'</AppendedData>\n</VTKFile>\n'
    return (head + '</VTKFile>\n').encode()
put('fuzz_vti', 'ascii.vti', vti('', '<DataArray type="UInt16" Name="s" format="ascii">' + ' '.join(map(str, ramp)) + '</DataArray>'))
raw = ramp.tobytes()
put('fuzz_vti', 'binary.vti', vti('header_type="UInt32"', '<DataArray type="UInt16" Name="s" format="binary">' +
                                  base64.b64encode(struct.pack('<I', len(raw)) + raw).decode() + '</DataArray>'))
blocks = [zlib.compress(raw[:32]), zlib.compress(raw[32:])]
zhead = struct.pack('<3I', 2, 32, 16) + struct.pack('<2I', *map(len, blocks))
put('fuzz_vti', 'zlib-binary.vti', vti('compressor="vtkZLibDataCompressor"', '<DataArray type="UInt16" Name="s" format="binary">' +
                                      base64.b64encode(zhead).decode() + base64.b64encode(b''.join(blocks)).decode() + '</DataArray>'))
put('fuzz_vti', 'appended-raw.vti', vti('header_type="UInt64"', '<DataArray type="UInt16" Name="s" format="appended" offset="0"/>',
                                        struct.pack('<Q', len(raw)) + raw))
put('fuzz_vti', 'mut-blocks.vti', vti('compressor="vtkZLibDataCompressor"', '<DataArray type="UInt16" Name="s" format="binary">' +
                                     base64.b64encode(struct.pack('<3I', 4000000000, 32, 16)).decode() + '</DataArray>'))
hydrogen = os.path.join(shared, 'vtk-hydrogen', 'hydrogen.vti')
if os.path.exists(hydrogen):
    put('fuzz_vti', 'real-hydrogen-head.vti', open(hydrogen, 'rb').read(3000))

# SLC
def rle(plane):
    out = bytearray()
    for i in range(0, len(plane), 100):
        chunk = plane[i:i + 100]
        out += bytes([0x80 | len(chunk)]) + chunk
    return bytes(out) + b'\0'
slc = b'11111\n4 3 2 8\n1.0 1.0 1.0\n1 0 0 1\n2 2 X' + bytes(12)
for z in range(2):
    plane = bytes(range(z * 12, z * 12 + 12))
    coded = rle(plane)
    slc += str(len(coded)).encode() + b' X' + coded
put('fuzz_slc', 'rle.slc', slc)
put('fuzz_slc', 'raw.slc', b'11111\n4 3 2 8\n1 1 1\n1 0 0 0\n0 0 X' + b'12 X' + bytes(12) + b'12 X' + bytes(12))
put('fuzz_slc', 'mut-huge.slc', b'11111\n1000000 1000000 1000000 8\n1 1 1\n1 0 0 1\n0 0 X1 X\x7f')
put('fuzz_slc', 'mut-runs.slc', b'11111\n4 3 1 8\n1 1 1\n1 0 0 1\n0 0 X3 X\x7f\x05\x00')
neghip = os.path.join(shared, 'vtk-neghip', 'neghip.slc')
if os.path.exists(neghip):
    put('fuzz_slc', 'real-neghip-head.slc', open(neghip, 'rb').read(200))

# TIFF (tifffile)
import io
def tif(**kwargs):
    buffer = io.BytesIO()
    data = kwargs.pop('data', ramp.reshape(2, 3, 4))
    kwargs.setdefault('photometric', 'minisblack')
    tifffile.imwrite(buffer, data, **kwargs)
    return buffer.getvalue()
put('fuzz_tiff', 'stack.tif', tif())
put('fuzz_tiff', 'imagej.tif', tif(imagej=True, resolution=(2.0, 2.0), metadata={'spacing': 3.0, 'unit': 'um'}))
put('fuzz_tiff', 'hyperstack.tif', tif(data=np.zeros((2, 2, 3, 4), np.uint16), imagej=True, metadata={'axes': 'ZCYX'}))
put('fuzz_tiff', 'deflate.tif', tif(compression='zlib'))
put('fuzz_tiff', 'bigtiff.tif', tif(bigtiff=True, byteorder='>'))
put('fuzz_tiff', 'tiled.tif', tif(data=np.zeros((1, 32, 32), np.float32), tile=(16, 16)))
put('fuzz_tiff', 'ome.tif', tif(data=np.zeros((2, 2, 3, 4), np.uint16), ome=True, metadata={'axes': 'CZYX', 'PhysicalSizeX': 0.5}))
put('fuzz_tiff', 'rgb.tif', tif(data=np.zeros((3, 4, 3), np.uint8), photometric='rgb'))
stack = tif()
put('fuzz_tiff', 'mut-truncated.tif', stack[:len(stack) // 2])
mutated = bytearray(stack)
i = mutated.find(struct.pack('<HHI', 256, 3, 1))  # ImageWidth (SHORT)
if i >= 0:
    struct.pack_into('<HHIH', mutated, i, 256, 3, 1, 60000)
put('fuzz_tiff', 'mut-width.tif', bytes(mutated))

# DICOM: built element by element (PS3.5), explicit and implicit little endian, big endian, a
# nested sequence, encapsulated pixel data, and cuts; the first bytes of a real slice.
def dicom_element(group, number, vr, value, explicit=True, little=True):
    e = '<' if little else '>'
    if len(value) % 2:
        value += b'\0' if vr in ('UI', 'OB') else b' '
    head = struct.pack(e + 'HH', group, number)
    if not explicit:
        return head + struct.pack(e + 'I', len(value)) + value
    if vr in ('OB', 'OW', 'SQ', 'UN', 'UT'):
        return head + vr.encode() + b'\0\0' + struct.pack(e + 'I', len(value)) + value
    return head + vr.encode() + struct.pack(e + 'H', len(value)) + value

def dicom(syntax='1.2.840.10008.1.2.1', explicit=True, little=True, extra=b'', pixels=None):
    meta = (dicom_element(2, 1, 'OB', b'\0\1') + dicom_element(2, 2, 'UI', b'1.2.840.10008.5.1.4.1.1.4') +
            dicom_element(2, 3, 'UI', b'1.2.3.4') + dicom_element(2, 0x10, 'UI', syntax.encode()))
    out = b'\0' * 128 + b'DICM' + dicom_element(2, 0, 'UL', struct.pack('<I', len(meta))) + meta
    e = '<' if little else '>'
    el = lambda g, n, vr, v: dicom_element(g, n, vr, v, explicit, little)
    out += el(8, 0x60, 'CS', b'MR') + extra + el(0x20, 0x32, 'DS', b'0\\0\\0') + el(0x20, 0x37, 'DS', b'1\\0\\0\\0\\1\\0')
    out += el(0x28, 2, 'US', struct.pack(e + 'H', 1)) + el(0x28, 4, 'CS', b'MONOCHROME2')
    out += el(0x28, 0x10, 'US', struct.pack(e + 'H', 3)) + el(0x28, 0x11, 'US', struct.pack(e + 'H', 4))
    out += el(0x28, 0x30, 'DS', b'0.5\\0.5') + el(0x28, 0x100, 'US', struct.pack(e + 'H', 16))
    out += el(0x28, 0x101, 'US', struct.pack(e + 'H', 16)) + el(0x28, 0x103, 'US', struct.pack(e + 'H', 0))
    out += pixels if pixels is not None else el(0x7fe0, 0x10, 'OW', ramp[:12].astype(e + 'u2').tobytes())
    return out
item = struct.pack('<HHI', 0xfffe, 0xe000, 0xffffffff) + dicom_element(8, 0x1150, 'UI', b'1.2.3') + \
    struct.pack('<HHI', 0xfffe, 0xe00d, 0)
sequence = struct.pack('<HH', 8, 0x1140) + b'SQ\0\0' + struct.pack('<I', 0xffffffff) + item + \
    struct.pack('<HHI', 0xfffe, 0xe0dd, 0)
fragments = struct.pack('<HH', 0x7fe0, 0x10) + b'OB\0\0' + struct.pack('<I', 0xffffffff) + \
    struct.pack('<HHI', 0xfffe, 0xe000, 0) + struct.pack('<HHI', 0xfffe, 0xe000, 4) + b'\xff\xd8\xff\xd9' + \
    struct.pack('<HHI', 0xfffe, 0xe0dd, 0)
put('fuzz_dicom', 'explicit.dcm', dicom())
put('fuzz_dicom', 'implicit.dcm', dicom('1.2.840.10008.1.2', explicit=False))
put('fuzz_dicom', 'big-endian.dcm', dicom('1.2.840.10008.1.2.2', little=False))
put('fuzz_dicom', 'sequence.dcm', dicom(extra=sequence))
put('fuzz_dicom', 'encapsulated.dcm', dicom('1.2.840.10008.1.2.4.50', pixels=fragments))
put('fuzz_dicom', 'mislabelled.dcm', dicom(explicit=False))
put('fuzz_dicom', 'mut-truncated.dcm', dicom()[:300])
put('fuzz_dicom', 'mut-open-sequence.dcm', dicom(extra=sequence[:-8]))
scout = os.path.join(shared, 'tcia-mr-scout-dicom', '1-1.dcm')
if os.path.exists(scout):
    put('fuzz_dicom', 'real-scout-head.dcm', open(scout, 'rb').read()[:4096])

# Transfer-function documents and --step strings, as the server and the command line get them.
put('fuzz_document', 'steps.json', '{"fathom": 1, "steps": [{"op": "median", "size": 3}, {"op": "gaussian", "sigma": 1.5},'
    ' {"op": "laplacian_sharpen", "enabled": false}]}')
put('fuzz_document', 'render.json', '{"fathom": 1, "steps": [], "render": {"mode": "dvr", "sample_distance": 0.5,'
    ' "view": {"azimuth": 30, "elevation": 20, "zoom": 1.5, "width": 64, "height": 48}, "crop": [0, 10, 0, 10, 0, 5]},'
    ' "coloring": {"colormap": "magma", "range": [10, 900], "opacity_points": [[10, 0], [900, 0.8]],'
    ' "layers": [{"low": 280, "center": 300, "high": 320, "color": [1, 0.5, 0.2], "opacity": 0.6}]}}')
put('fuzz_document', 'channels.json', '{"fathom": 1, "steps": [{"op": "gaussian", "sigma": 1}], "channels": ['
    '{"channel": 0, "steps": [{"op": "median", "size": 3}], "coloring": {"colormap": "green"}},'
    ' {"channel": 1, "enabled": false}]}')
put('fuzz_document', 'intensity.json', '{"fathom": 1, "steps": [{"op": "intensity_map", "points": [[0, 0], [100, 1]]},'
    ' {"op": "window", "low": 0, "high": 50}, {"op": "equalize", "bins": 256}]}')
put('fuzz_document', 'mut-huge.json', '{"fathom": 1, "steps": [{"op": "gaussian", "sigma": 1e400}]}')
put('fuzz_document', 'mut-version.json', '{"fathom": 99, "steps": []}')
for name, text in [('gaussian', 'gaussian:sigma=1.5,physical=true'), ('median', 'median'),
                   ('points', 'intensity_map:points=[[0,0],[100,1]]'), ('points-short', 'intensity_map:points=0:0;100:1'),
                   ('window', 'window:low=10,high=200'), ('diffusion', 'diffusion:iterations=5,conductance=0.3'),
                   ('unsharp', 'unsharp:k=0.7,size=5'), ('mut-unknown', 'gaussian:sgima=1'),
                   ('mut-range', 'median:size=1e300')]:
    put('fuzz_step', name + '.txt', text)

# OME-Zarr metadata: the first character picks Zarr v2 (.zarray) or v3 (an array's zarr.json).
zarr_seeds = {
    'v2-raw.txt': '0{"zarr_format": 2, "shape": [2, 2, 4], "chunks": [2, 2, 4], "dtype": "<u2", "compressor": null, "fill_value": 0, "order": "C", "filters": null}',
    'v2-slash-f.txt': '0{"zarr_format": 2, "shape": [2, 3, 5], "chunks": [2, 2, 4], "dtype": ">f4", "compressor": null, "fill_value": "NaN", "order": "F", "filters": null, "dimension_separator": "/"}',
    'v2-zlib.txt': '0{"zarr_format": 2, "shape": [1, 1, 8], "chunks": [1, 1, 8], "dtype": "|u1", "compressor": {"id": "zlib", "level": 1}, "fill_value": 0}',
    'v3-bytes.txt': '1{"zarr_format": 3, "node_type": "array", "shape": [2, 2, 4], "data_type": "uint16", "chunk_grid": {"name": "regular", "configuration": {"chunk_shape": [2, 2, 4]}}, "chunk_key_encoding": {"name": "default"}, "fill_value": 0, "codecs": [{"name": "bytes", "configuration": {"endian": "little"}}]}',
    'v3-transpose.txt': '1{"zarr_format": 3, "node_type": "array", "shape": [2, 2, 4], "data_type": "int16", "chunk_grid": {"name": "regular", "configuration": {"chunk_shape": [2, 2, 4]}}, "fill_value": 7, "codecs": [{"name": "transpose", "configuration": {"order": [2, 1, 0]}}, {"name": "bytes", "configuration": {"endian": "big"}}, {"name": "crc32c"}]}',
    'v3-shard.txt': '1{"zarr_format": 3, "node_type": "array", "shape": [2, 2, 4], "data_type": "uint8", "chunk_grid": {"name": "regular", "configuration": {"chunk_shape": [2, 2, 4]}}, "fill_value": 0, "codecs": [{"name": "sharding_indexed", "configuration": {"chunk_shape": [1, 1, 4], "codecs": [{"name": "bytes"}], "index_codecs": [{"name": "bytes"}, {"name": "crc32c"}], "index_location": "end"}}]}',
    'mut-huge.txt': '0{"zarr_format": 2, "shape": [100000, 100000, 100000], "chunks": [1, 1, 1], "dtype": "<f8", "compressor": null, "fill_value": 0}',
}
for name, text in zarr_seeds.items():
    put('fuzz_zarr', name, text)
print('corpus written')
