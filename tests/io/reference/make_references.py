"""Prints the independent reference numbers that tests/io/SharedDataTest.cpp checks.

Usage: /usr/bin/python3 tests/io/reference/make_references.py [SHARED_DATA_DIR]
(default: ../shared/data beside the repository). Needs Debian's python3-numpy, python3-nibabel,
python3-tifffile and python3-pydicom.
"""
import numpy as np, nibabel as nib, tifffile, pydicom, glob, os, sys, zlib, base64, re, struct
D = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', '..', '..', 'shared', 'data')
def stats(name, arr, dims, dtype, spacing, channels, extra=''):
    a=np.asarray(arr, dtype=np.float64)
    print(f'{name}: dims={dims} type={dtype} spacing={spacing} channels={channels} min={a.min():.10g} max={a.max():.10g} mean={a.mean():.12g} std={a.std():.12g} {extra}')
# NIfTI via nibabel
for f in ['ct-engine/engine.nii.gz','ct-head-pitch/CT_pitch.nii.gz','mni-avg152t1/avg152T1_RL_nifti.nii.gz']:
    img=nib.load(f'{D}/{f}'); d=img.get_fdata(dtype=np.float64)
    aff=img.affine
    sp=np.sqrt((aff[:3,:3]**2).sum(0))
    stats(f, d, img.shape, img.get_data_dtype(), tuple(np.round(sp,9)), 1, f'zooms={img.header.get_zooms()} origin={aff[:3,3]} dir={np.round(aff[:3,:3]/sp,9).tolist()}')
# TIFF via tifffile
for f in ['neubias-dna-confocal-widefield/xyzc_16bit__dna_conf_wf.tif','brainreg-mouse-brain-100um/downsampled.tiff','neubias-spots/xyz_16bit__spots.tif','neubias-drosophila-nuclear-envelope/xyz_nuclear_envelope_drosophila.tif','arabidopsis-embryo/arabidopsis-embryo.tif','widefield-bead/data.tif','cells3d-nucleus-crop/nucleus.tif']:
    with tifffile.TiffFile(f'{D}/{f}') as t:
        a=t.asarray(); ij=t.imagej_metadata; p=t.pages[0]
        xr=p.tags.get('XResolution'); 
        xr = xr.value if xr else None
        extra=f'shape={a.shape} axes={t.series[0].axes} ij={ {k:v for k,v in (ij or {}).items() if k in ("channels","slices","frames","spacing","unit","images")} } xres={xr} byteorder={t.byteorder}'
        ch = a.shape[1] if t.series[0].axes=='ZCYX' else 1
        if ch>1:
            for c in range(ch): stats(f+f'[c{c}]', a[:,c], None, a.dtype, None, ch)
        stats(f, a, a.shape[::-1], a.dtype, None, ch, extra)
# cellfinder folder
files=sorted(glob.glob(f'{D}/cellfinder-stpt-cells/ch0/*.tif'))
a=np.stack([tifffile.imread(x) for x in files])
with tifffile.TiffFile(files[0]) as t: bo=t.byteorder
stats('cellfinder ch0', a, a.shape[::-1], a.dtype, None, 1, f'files={len(files)} byteorder={bo}')
# NRRD headsq: numpy over the slice files
a=np.concatenate([np.fromfile(f'{D}/vtk-headsq-quarter/quarter.{i}', dtype='<i2') for i in range(1,94)])
stats('quarter.nhdr', a, (64,64,93), 'int16', (3.2,3.2,1.5), 1)
# MetaImage
a=np.fromfile(f'{D}/vtk-headmr/HeadMRVolume.raw', dtype=np.uint8)
stats('HeadMRVolume.mhd', a, (48,62,42), 'uint8', (4,4,4), 1, f'n={a.size}')
# legacy VTK binary, big-endian u8
b=open(f'{D}/vtk-ironprot/ironProt.vtk','rb').read()
i=b.index(b'LOOKUP_TABLE default\n')+len(b'LOOKUP_TABLE default\n')
a=np.frombuffer(b[i:i+68**3], dtype='>u1'); stats('ironProt.vtk', a, (68,68,68),'uint8',(1,1,1),1, f'extra_bytes={len(b)-i-68**3}')
# VTI: base64 header + zlib blocks
t=open(f'{D}/vtk-hydrogen/hydrogen.vti').read()
m=re.search(r'format="binary"[^>]*>\s*(\S+)\s*<', t); s=m.group(1)
hdr=base64.b64decode(s[:8]); nb=struct.unpack('<I',hdr[:4])[0]
hl=(3+nb)*4; hc=((hl+2)//3)*4; h=struct.unpack(f'<{3+nb}I', base64.b64decode(s[:hc])[:hl])
data=base64.b64decode(s[hc:]); out=b''; pos=0
for k in range(nb): out+=zlib.decompress(data[pos:pos+h[3+k]]); pos+=h[3+k]
a=np.frombuffer(out, dtype='<f4'); stats('hydrogen.vti', a,(64,64,64),'float32',(1,1,1),1,f'blocks={nb}')
# SLC: RLE as vtkSLCReader
b=open(f'{D}/vtk-neghip/neghip.slc','rb').read()
x=b.index(b'X')+1+3*100*100; vol=bytearray()
for z in range(66):
    m=re.match(rb'\s*(\d+) X', b[x:]); n=int(m.group(1)); x+=m.end(); src=b[x:x+n]; x+=n; j=0; out=bytearray()
    while j<len(src):
        c=src[j]; j+=1; r=c&0x7f
        if r==0: break
        if c&0x80: out+=src[j:j+r]; j+=r
        else: out+=bytes([src[j]])*r; j+=1
    assert len(out)==66*66; vol+=out
stats('neghip.slc', np.frombuffer(bytes(vol),np.uint8),(66,66,66),'uint8',(1,1,1),1)
# DICOM via pydicom
ds=[pydicom.dcmread(f) for f in sorted(glob.glob(f'{D}/tcia-mr-scout-dicom/*.dcm'))]
n=np.cross(np.array(ds[0].ImageOrientationPatient[:3],float),np.array(ds[0].ImageOrientationPatient[3:],float))
ds.sort(key=lambda d: float(np.dot(n, np.array(d.ImagePositionPatient,float))))
vals=[]
for d in ds:
    s=float(getattr(d,'RescaleSlope',1)); ic=float(getattr(d,'RescaleIntercept',0)); vals.append(d.pixel_array*s+ic)
a=np.stack(vals); pos=[np.dot(n,np.array(d.ImagePositionPatient,float)) for d in ds]
stats('dicom', a, a.shape[::-1], ds[0].pixel_array.dtype, (float(ds[0].PixelSpacing[1]), float(ds[0].PixelSpacing[0]), pos[1]-pos[0]), 1, f'series={set(d.SeriesInstanceUID for d in ds)} ipp0={list(ds[0].ImagePositionPatient)} iop={list(ds[0].ImageOrientationPatient)} positions={pos} slope={[getattr(d,"RescaleSlope",None) for d in ds]}')
