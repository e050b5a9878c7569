// The lighting rig: three directional lights of different colours (the paper's section 4.1:
// with three differently coloured lights the image determines the normal), Lambert diffuse
// and Blinn-Phong specular, an ambient term and an exposure; output sRGB-encoded.

uniform vec3 u_light_dir[3];    // unit vectors towards each light, world space
uniform vec3 u_light_color[3];
uniform vec3 u_ambient;
uniform vec3 u_diffuse;         // material albedo
uniform vec3 u_specular;
uniform float u_shininess;
uniform float u_exposure;

vec3 shade_albedo(vec3 n, vec3 to_eye, vec3 albedo) {  // albedo: u_diffuse, or textured (texture.glsl)
    vec3 c = u_ambient * albedo;
    for (int i = 0; i < 3; ++i) {
        vec3 l = u_light_dir[i];
        float d = max(dot(n, l), 0.0);
        float s = d > 0.0 ? pow(max(dot(n, normalize(l + to_eye)), 0.0), u_shininess) : 0.0;
        c += u_light_color[i] * (albedo * d + u_specular * s);
    }
    return c * u_exposure;
}

vec3 shade(vec3 n, vec3 to_eye) { return shade_albedo(n, to_eye, u_diffuse); }

vec4 encode(vec3 linear) {
    return vec4(pow(clamp(linear, 0.0, 1.0), vec3(1.0 / 2.2)), 1.0);
}
