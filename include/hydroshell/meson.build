version_conf = configuration_data({'HS_VERSION' : '"' + meson.project_version() + '"'})
hs_version_h = configure_file(input : 'version.h.in', output : 'version.h', configuration : version_conf)
