#include "sim/sensors/camera_shading.hpp"

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>

#include <stdexcept>
#include <string>

namespace sylva::sim {
namespace {

// The vertex shader (see camera_shading.hpp). gl_Position is ftransform(), the fixed pipeline's
// own transform, so that depths are the same.
std::string VertexShader(bool ids, const std::vector<bool>& directional) {
  std::string s = R"(#version 130
uniform sampler2D surface, surface_id;
uniform vec4 agent_id;
out vec4 colour;
flat out vec4 id;
// The fixed pipeline's specular factor (n.h)^shininess, which is 1 at a shininess of 0 (GLSL's pow
// leaves 0^0 undefined).
float Specular(vec3 n, vec3 l, vec3 v) {
  return gl_FrontMaterial.shininess > 0.0 ? pow(max(dot(n, normalize(l + v)), 0.0), gl_FrontMaterial.shininess) : 1.0;
}
void main() {
  gl_Position = ftransform();
  vec4 eye = gl_ModelViewMatrix * gl_Vertex;
  vec3 n = normalize(gl_NormalMatrix * gl_Normal), v = -normalize(eye.xyz), l;
  float nl, attenuation, d, spot;
  vec4 c = gl_FrontMaterial.emission + gl_LightModel.ambient * gl_Color;
)";
  for (std::size_t i = 0; i < directional.size(); ++i) {
    const std::string L = "gl_LightSource[" + std::to_string(i) + "]";
    if (directional[i]) {
      s += "  l = normalize(" + L + ".position.xyz);\n  attenuation = 1.0;\n";
    } else {
      s += "  l = " + L + ".position.xyz - eye.xyz;\n  d = length(l);\n  l /= d;\n";
      s += "  attenuation = 1.0 / (" + L + ".constantAttenuation + d * (" + L +
           ".linearAttenuation + d * " + L + ".quadraticAttenuation));\n";
      s += "  spot = dot(-l, normalize(" + L + ".spotDirection));\n";
      s += "  if (" + L + ".spotCutoff < 180.0) attenuation *= spot >= " + L +
           ".spotCosCutoff ? pow(spot, " + L + ".spotExponent) : 0.0;\n";
    }
    s += "  nl = max(dot(n, l), 0.0);\n";
    s += "  c += attenuation * (" + L + ".ambient * gl_Color + nl * " + L + ".diffuse * gl_Color";
    s += " + (nl > 0.0 ? Specular(n, l, v) : 0.0) * " + L +
         ".specular * gl_FrontMaterial.specular);\n";
  }
  s += R"(  c.a = gl_Color.a;
  colour = clamp(c, 0.0, 1.0) * textureLod(surface, gl_MultiTexCoord0.xy, 0.0);
)";
  if (ids)
    s += "  id = textureSize(surface, 0).x == 1 ? agent_id : textureLod(surface_id, "
         "gl_MultiTexCoord0.xy, 0.0);\n";
  return s + "}\n";
}

}  // namespace

unsigned CompileCameraProgram(bool ids, const std::vector<bool>& directional,
                              const std::array<float, 4>& agent_id) {
  const auto stage = [](GLenum type, const std::string& source) {
    const GLuint shader = glCreateShader(type);
    const char* text = source.c_str();
    glShaderSource(shader, 1, &text, nullptr);
    glCompileShader(shader);
    GLint ok = 0;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      char log[1024] = {};
      glGetShaderInfoLog(shader, sizeof(log), nullptr, log);
      glDeleteShader(shader);
      throw std::runtime_error(std::string("camera: the GL cannot compile its shader: ") + log);
    }
    return shader;
  };
  const std::string fragment = std::string(
                                   "#version 130\nin vec4 colour;\nflat in vec4 id;\nvoid main() "
                                   "{\n  gl_FragData[0] = colour;\n") +
                               (ids ? "  gl_FragData[1] = id;\n" : "") + "}\n";
  const GLuint vs = stage(GL_VERTEX_SHADER, VertexShader(ids, directional));
  GLuint fs = 0;
  try {
    fs = stage(GL_FRAGMENT_SHADER, fragment);
  } catch (const std::runtime_error&) {
    glDeleteShader(vs);
    throw;
  }
  const GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    glDeleteProgram(program);
    throw std::runtime_error("camera: the GL cannot link its shader program");
  }
  glUseProgram(program);
  glUniform1i(glGetUniformLocation(program, "surface"), 0);
  glUniform1i(glGetUniformLocation(program, "surface_id"), 1);
  glUniform4fv(glGetUniformLocation(program, "agent_id"), 1, agent_id.data());
  glUseProgram(0);
  return program;
}

}  // namespace sylva::sim
