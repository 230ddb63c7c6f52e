# Regenerates src/kinematics/presets.hpp from markersets/*.toml: python3 src/kinematics/embed_presets.py
import os
root=os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..')
names=['paper','pig-sagittal','helen-hayes']
out=['#pragma once','// GENERATED from markersets/*.toml (the test Markersets.EmbeddedPresetsMatchFiles checks they agree).',
 '// The preset texts are compiled in so an installed binary always has them.','#include <string_view>','',
 'namespace gaitcmp::detail {','','struct PresetText {','    std::string_view name;','    std::string_view text;','};','',
 'inline constexpr PresetText kPresets[] = {']
for n in names:
    t=open(f'{root}/markersets/{n}.toml').read()
    assert ')toml"' not in t
    out.append(f'    {{"{n}", R"toml({t})toml"}},')
out+=['};','','}  // namespace gaitcmp::detail','']
open(f'{root}/src/kinematics/presets.hpp','w').write('\n'.join(out))
